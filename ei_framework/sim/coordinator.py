"""The single call point of every coordination decision, and where the Effectiveness Index is computed.

A conflict (or blocked) event from the kernel reaches :meth:`Coordinator.on_conflict`. There the robot's
learner is told what its previous choice cost (the reward, from the robot's own intervals: from that
conflict to the end of its manoeuvre, and from then to now), picks the action for this conflict, and the
action's coordination method installs a manoeuvre in the kernel.

When the learner's choice never varies and the method offers a kernel reflex, the kernel applies the
reflex itself and Python is not called per conflict at all; the interval books (kept in the kernel for every
path, as it logs each event) and the telemetry are the same either way.

When the learner, the reward and every state feature describe themselves in the kernel's terms and every
action has a reflex for both triggers, a kernel-resident Q learner decides instead (the same rules, the
same intervals, the same order as ``on_conflict``), and its choices come back in the log's ``action``
column. The Python classes remain the reference; everything else takes the Python path.
"""

from __future__ import annotations

import random
from collections import deque
from numbers import Integral

from ei_framework import _kernel
from ei_framework.api.coordination import Conflict, CoordinationMethod, Reflex
from ei_framework.api.errors import PluginFailure
from ei_framework.api.learning import (
    KernelFeature,
    KernelHeading,
    KernelPosition,
    KernelReward,
    KernelTask,
    Learner,
    Reward,
    StateFeature,
)
from ei_framework.api.view import StateView

TRIGGERS = (_kernel.CONFLICT, _kernel.BLOCKED)
ASK = Reflex(_kernel.REFLEX_ASK)
"""No reflex: the kernel stops and Python decides."""


class Coordinator:
    """Per-robot learning over an action set of coordination methods."""

    def __init__(
        self,
        actions: list[CoordinationMethod],
        learner: Learner,
        reward: Reward,
        features: list[StateFeature],
        view: StateView,
        fleet: _kernel.Fleet,
        *,
        use_reflexes: bool = True,
        use_kernel_learner: bool = True,
        trace: bool = False,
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
        self.decisions = 0  # conflicts decided in Python
        # Per robot, the actions decided in Python whose episode the telemetry has not costed yet: it takes
        # them as the log's episodes complete, so this holds about one drain interval of decisions.
        self.pending_actions: list[deque[int]] = [deque() for _ in range(n)]
        # With ``trace``, every decision and cost of the run is kept too (tests compare them with the log);
        # without, nothing grows with the run's length.
        self.trace = trace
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
            fleet.set_reflex(-1, trigger, reflex if reflex is not None else ASK)
        # The task feature's kernel value is pushed at each task change (see task_changed), if one is used.
        self.task_feature: StateFeature | None = None
        self.kernel_classes = False  # whether the installed kernel learner chooses class, then member
        self.kernel_learner = (
            use_reflexes
            and use_kernel_learner
            and self.reflex_action is None
            and self._install_kernel_learner()
        )

    def _install_kernel_learner(self) -> bool:
        """Hand every decision to the kernel if all parts allow it; False leaves the Python path."""
        learner = self.learner
        program = learner.kernel_program()
        if program is None:
            return False
        # The kernel draws either of the two streams a learner may declare, seeded as the learner's own.
        source = type(learner).random_source
        if source is not _kernel.Random and source is not random.Random:
            return False
        answers: list[tuple[Reflex, Reflex]] = []
        for action in self.actions:
            on_conflict, on_blocked = (action.reflex(t) for t in TRIGGERS)
            if on_conflict is None or on_blocked is None:
                return False
            answers.append((on_conflict, on_blocked))
        if self.reward.kernel_reward() is not KernelReward.EFFECTIVENESS_INDEX:
            return False
        features = self.features if learner.uses_state else []
        specs: list[KernelFeature] = []
        for feature in features:
            spec = feature.kernel_feature()
            if spec is None:
                return False
            specs.append(spec)
        # The kernel keeps one task value per robot, so at most one feature may be pushed into it.
        if sum(isinstance(spec, KernelTask) for spec in specs) > 1:
            return False
        self.fleet.install_learner(
            _kernel.LearnerParams(
                rho=program.rho,
                epsilon=program.epsilon,
                gamma=program.gamma,
                multistate=program.multistate,
                classes=list(program.classes),
                mersenne=source is random.Random,
            ),
            [_kernel_feature(spec) for spec in specs],
            answers,
            program.seed,
        )
        self.kernel_classes = bool(program.classes)
        for feature, spec in zip(features, specs, strict=True):
            if isinstance(spec, KernelTask):
                self.task_feature = feature
                for robot in range(self.fleet.robot_count):
                    self.task_changed(robot)
        return True

    def task_changed(self, robot: int) -> None:
        """The robot's task changed: give the kernel learner the task feature's new value."""
        if self.task_feature is not None:
            self.fleet.set_task_state(robot, self.task_feature.observe(robot, self.view))

    def greedy_action(self, robot: int, state: int) -> int:
        """The learner's choice without exploring, from the kernel's tables when the kernel decides."""
        if self.kernel_learner:
            return self.fleet.learner_greedy(robot, state)
        return self.learner.greedy_action(robot, state)

    def greedy_member(self, robot: int, cls: int) -> int | None:
        """The learner's member of class ``cls`` now (None if it does not choose members).

        From the kernel's tables when the kernel decides: the Python learner's tables then never learn.
        """
        if self.kernel_learner and self.kernel_classes:
            return self.fleet.learner_greedy_member(robot, cls)
        return self.learner.greedy_member(robot, cls)

    def state_of(self, robot: int) -> int:
        """Mixed-radix combination of the state features (0 when there are none)."""
        state = 0
        for feature in self.features:
            state = state * feature.size + feature.observe(robot, self.view)
        return state

    def on_conflict(self, conflict: Conflict) -> None:
        """Reward the previous choice, choose anew, and let the chosen method answer."""
        robot = conflict.robot
        learner = self.learner
        state = self.state_of(robot) if learner.uses_state else 0
        cost = self.previous_cost(robot, conflict.time_s)
        if cost is not None:
            try:
                learner.update(robot, self.previous_action[robot], cost, self.previous_state[robot], state)
            except Exception as error:
                raise _failure("learner", learner, f"update(robot={robot})", error) from error
        try:
            action = learner.choose(robot, state)
        except Exception as error:
            raise _failure("learner", learner, f"choose(robot={robot}, state={state})", error) from error
        self.answer(conflict, action, state)

    def previous_cost(self, robot: int, now: float) -> float | None:
        """The cost of the robot's previous choice, ended by its conflict at ``now``; None at its first.

        Read at the conflict itself, before any answer: the robot's latest resume closes the active interval.
        ``ei_framework.env`` calls this and :meth:`answer` in place of ``on_conflict``, so an outside learner
        sees the same costs in the same order as the built-in ones.
        """
        if self.previous_action[robot] < 0:
            return None
        resumed = float(self._last_resume[robot])
        cost = self.reward.cost(resumed - self.previous_conflict[robot], now - resumed)
        if self.trace:
            self.costs.append(cost)
        return cost

    def answer(self, conflict: Conflict, action: int, state: int) -> None:
        """Let action ``action`` answer the conflict and remember the choice (observed in ``state``)."""
        robot = conflict.robot
        # A negative index would silently pick an action from the end of the list.
        if not ((type(action) is int or isinstance(action, Integral)) and 0 <= action < len(self.actions)):
            labels = ", ".join(f"{k} {a.describe()}" for k, a in enumerate(self.actions))
            name = self.learner.plugin_name
            raise PluginFailure(
                f"learner {name!r}: choose(robot={robot}, state={state}) returned {action!r}, "
                f"not an action index; allowed: 0..{len(self.actions) - 1} ({labels})"
            )
        method = self.actions[action]
        try:
            method.respond(conflict)
        except Exception as error:
            call = f"respond(robot={robot}, t={conflict.time_s:g} s)"
            raise _failure("method", method, call, error) from error
        if self._manoeuvre[robot] == _kernel.MANOEUVRE_NONE:
            # A method may decide to carry on; a zero-length manoeuvre records that as an instant answer,
            # which keeps conflicts and manoeuvre ends paired for the interval books.
            self.fleet.begin_proceed(robot, 0.0)
        self.previous_action[robot] = action
        self.previous_state[robot] = state
        self.previous_conflict[robot] = conflict.time_s
        self.decisions += 1
        self.pending_actions[robot].append(action)
        if self.trace:
            self.decision_times.append(conflict.time_s)
            self.decision_robots.append(robot)
            self.decision_actions.append(action)


def _failure(kind: str, plugin: object, call: str, error: Exception) -> PluginFailure:
    """The error of a plugin call, naming the plugin, its class and the call."""
    name = getattr(plugin, "plugin_name", type(plugin).__name__)
    where = f"{type(plugin).__module__}.{type(plugin).__qualname__}"
    return PluginFailure(f"{kind} {name!r} ({where}): {call} raised {type(error).__name__}: {error}")


def _kernel_feature(spec: KernelFeature) -> _kernel.StateFeature:
    """The kernel object of a feature description."""
    if isinstance(spec, KernelPosition):
        return _kernel.StateFeature.position(spec.x_cells, spec.y_cells, spec.width, spec.height)
    if isinstance(spec, KernelHeading):
        return _kernel.StateFeature.heading(spec.bins)
    return _kernel.StateFeature.task(spec.values)
