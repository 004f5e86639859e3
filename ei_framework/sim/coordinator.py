"""The single call point of every coordination decision, and where the Effectiveness Index is computed.

A conflict (or blocked) event from the kernel reaches :meth:`Coordinator.on_conflict`. There the robot's
learner is told what its previous choice cost (the reward, from the robot's own intervals: from that
conflict to the end of its manoeuvre, and from then to now), picks the action for this conflict, and the
action's coordination method installs a manoeuvre in the kernel.

When the learner's choice never varies and the method offers a kernel reflex, the kernel applies the
reflex itself and Python is not called per conflict at all; the interval books and the telemetry then
come from the kernel's event log, with the same formulas.
"""

from __future__ import annotations

from ei_framework import _kernel
from ei_framework.api.coordination import Conflict, CoordinationMethod
from ei_framework.api.learning import Learner, Reward, StateFeature

TRIGGERS = (_kernel.CONFLICT, _kernel.BLOCKED)


class Coordinator:
    """Per-robot learning over an action set of coordination methods."""

    def __init__(
        self,
        actions: list[CoordinationMethod],
        learner: Learner,
        reward: Reward,
        features: list[StateFeature],
        view: object,
        fleet: _kernel.Fleet,
        *,
        use_reflexes: bool = True,
    ) -> None:
        self.actions = actions
        self.learner = learner
        self.reward = reward
        self.features = features
        self.view = view
        self.fleet = fleet
        n = fleet.robot_count
        # Views into kernel memory stay valid for the fleet's life; fetching them once saves a numpy
        # object per conflict.
        self._last_resume = fleet.last_resume_time
        self._manoeuvre = fleet.manoeuvre_kinds
        self.previous_action = [-1] * n
        self.previous_state = [0] * n
        self.previous_conflict = [0.0] * n
        self.decision_times: list[float] = []
        self.decision_robots: list[int] = []
        self.decision_actions: list[int] = []
        self.costs: list[float] = []
        constant = learner.constant_action
        reflexes = (
            [actions[constant].reflex(t) for t in TRIGGERS] if use_reflexes and constant is not None else []
        )
        # Only a method with a reflex for every trigger leaves Python out entirely; anything else asks, so
        # that every conflict of a robot passes the same way and its intervals stay consistent.
        self.reflex_action = constant if reflexes and all(r is not None for r in reflexes) else None
        for k, trigger in enumerate(TRIGGERS):
            reflex = reflexes[k] if self.reflex_action is not None else None
            if reflex is None:
                fleet.set_reflex(-1, trigger, _kernel.REFLEX_ASK)
            else:
                fleet.set_reflex(
                    -1,
                    trigger,
                    reflex.kind,
                    reflex.duration_s,
                    reflex.speed,
                    reflex.angle_rad,
                    reflex.spread_rad,
                )

    @property
    def decisions(self) -> int:
        """Conflicts decided in Python."""
        return len(self.decision_actions)

    def state_of(self, robot: int) -> int:
        """Mixed-radix combination of the state features (0 when there are none)."""
        state = 0
        for feature in self.features:
            state = state * feature.size + feature.observe(robot, self.view)
        return state

    def on_conflict(self, conflict: Conflict) -> None:
        """Reward the previous choice, choose anew, and let the chosen method answer."""
        robot = conflict.robot
        now = conflict.time_s
        learner = self.learner
        state = self.state_of(robot) if learner.uses_state else 0
        previous = self.previous_action[robot]
        if previous >= 0:
            resumed = float(self._last_resume[robot])
            cost = self.reward.cost(resumed - self.previous_conflict[robot], now - resumed)
            learner.update(robot, previous, cost, self.previous_state[robot], state)
            self.costs.append(cost)
        action = learner.choose(robot, state)
        self.actions[action].respond(conflict)
        if self._manoeuvre[robot] == _kernel.MANOEUVRE_NONE:
            # A method may decide to carry on; a zero-length manoeuvre records that as an instant answer,
            # which keeps conflicts and manoeuvre ends paired for the interval books.
            self.fleet.begin_proceed(robot, 0.0)
        self.previous_action[robot] = action
        self.previous_state[robot] = state
        self.previous_conflict[robot] = now
        self.decision_times.append(now)
        self.decision_robots.append(robot)
        self.decision_actions.append(action)
