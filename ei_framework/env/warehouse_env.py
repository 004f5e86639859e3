"""The warehouse as a PettingZoo AEC environment: each robot is an agent that acts at its own conflicts.

The kernel stops at every conflict of a run whose learner is not constant and has no kernel program; that
is the path a built-in Python learner takes, and here :meth:`Simulation.decisions` yields those conflicts
to the environment instead of to the learner. So one ``step`` answers the selected robot's conflict with
the chosen action (the action's coordination method installs its manoeuvre) and advances the kernel, the
whole fleet at once, to the next conflict of any robot, whose robot becomes ``agent_selection``. Robots
between their conflicts are never stepped: ``agent_iter`` visits robots in the order their conflicts
happen, and a robot may come twice in a row.

Reward: when a robot reaches its next conflict, the configured reward plugin's cost of its previous choice
(the Effectiveness Index by default) becomes known; ``last()`` gives it negated, so higher is better. It is
the very number a built-in learner's ``update`` receives, in the same order. A robot's first decision has
no previous choice (reward 0), and the last choice of each robot, cut by the end of the run, gets none
(reward 0 on truncation), as a built-in learner gets no update for it.

End: the run ends at ``duration`` simulated seconds, a time limit, so every robot is *truncated* (not
terminated) together; each then takes its final ``step(None)``, PettingZoo's dead step. ``summary()``
gives the run's results record, the one ``ei-run`` would write.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from typing import Any, ClassVar

import gymnasium
import numpy as np
import numpy.typing as npt
from pettingzoo import AECEnv

from ei_framework import _kernel
from ei_framework.api import STATE_FEATURES
from ei_framework.api.coordination import Conflict
from ei_framework.env.config import env_spec
from ei_framework.env.observation import ConeRule, FleetViews, ObservationLayout
from ei_framework.env.outside_learner import OutsideLearner
from ei_framework.run_api import Overrides
from ei_framework.sim.motion import fleet_params
from ei_framework.sim.simulation import Simulation

DEFAULT_NEAREST_OBSTACLES = 3


def _feature(choice: Any, world: Any) -> Any:
    cls = STATE_FEATURES.get(choice.name)
    return cls(choice.params if choice.params is not None else cls.Params(), world)


class WarehouseEnv(AECEnv):
    """PettingZoo AEC environment over one configured warehouse run per episode.

    Args:
        overrides: The run, as for ``ei_framework.run`` (``["robots=20", "actions=paper_base"]`` or a
            mapping). ``learner``, ``replications``, ``jobs`` and ``render`` keep their defaults.
        render_mode: None or ``"rgb_array"`` (``render()`` then returns the top-down picture).
        nearest_obstacles: How many of the nearest obstacles in the cone the observation lists.

    Attributes:
        action_labels: The configured action set, one label per ``Discrete`` action (``repel(20ms)``).
        observation_names: One name per observation field (``ei_framework.env.observation``).
    """

    metadata: ClassVar[dict[str, Any]] = {
        "name": "ei_warehouse_v0",
        "render_modes": ["rgb_array"],
        "render_fps": 10,
    }

    def __init__(
        self,
        overrides: Overrides = None,
        *,
        render_mode: str | None = None,
        nearest_obstacles: int = DEFAULT_NEAREST_OBSTACLES,
    ) -> None:
        super().__init__()
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode={render_mode!r} is invalid; allowed: None, 'rgb_array'")
        self.render_mode = render_mode
        self._spec = env_spec(overrides)
        spec = self._spec
        self.possible_agents = [f"robot_{i}" for i in range(spec.robots)]
        self._index = {name: i for i, name in enumerate(self.possible_agents)}
        features = [_feature(c, spec.world) for c in spec.state]
        rule = ConeRule.of(fleet_params(spec.world, spec.motion, dt=spec.dt_s, seed=0))
        self._layout = ObservationLayout(
            features, nearest_obstacles, rule, spec.world.max_velocity, spec.end_s
        )
        self.observation_names = self._layout.names
        n_actions = len(spec.actions or (spec.method,))
        self._action_space = gymnasium.spaces.Discrete(n_actions)
        self._observation_space = gymnasium.spaces.Box(self._layout.low, self._layout.high, dtype=np.float32)
        self._next_seed = spec.seed
        self._sim: Simulation | None = None
        self.action_labels: tuple[str, ...] = ()
        self.agents: list[str] = []

    # ---- spaces
    def observation_space(self, agent: str) -> gymnasium.spaces.Box:
        """The same Box for every robot (``observation_names`` names its fields)."""
        return self._observation_space

    def action_space(self, agent: str) -> gymnasium.spaces.Discrete:
        """``Discrete(len(action set))``: action k applies ``action_labels[k]``."""
        return self._action_space

    # ---- episode
    @property
    def episode_seed(self) -> int:
        """The framework seed of the current episode (as ``ei-run seed=...``): world, plugins, kernel."""
        return self._simulation().spec.seed

    @property
    def learner_seed(self) -> int:
        """The seed a built-in learner of this episode gets (``Learner.seed``, drawn from the learner stream).

        ``stateless_q`` draws its choices from ``_kernel.Random(learner_seed)``; an outside learner that
        wants that same stream seeds its own generator with it.
        """
        return self._simulation().coordinator.learner.seed

    def reset(self, seed: int | None = None, options: dict[str, Any] | None = None) -> None:
        """Start a run: ``seed`` as ``ei-run seed=...``; without one, the config's seed, then the next one.

        ``options`` are accepted for the API's sake; the environment defines none (the run is fixed by the
        overrides given at construction).
        """
        if seed is not None:
            if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or seed < 0:
                raise ValueError(f"seed={seed!r} is invalid: must be an integer >= 0")
            self._next_seed = int(seed)
        spec = dataclasses.replace(self._spec, seed=self._next_seed)
        self._next_seed += 1
        self._sim = Simulation(spec, OutsideLearner)
        self._coordinator = self._sim.coordinator
        self._views = FleetViews.of(self._sim.fleet)
        self.action_labels = self._coordinator.learner.actions.labels
        self._decisions = self._sim.decisions()
        self._conflict: Conflict | None = None
        self._blocked = np.zeros(spec.robots, dtype=bool)
        self.agents = list(self.possible_agents)
        self.rewards = dict.fromkeys(self.agents, 0.0)
        self._cumulative_rewards = dict.fromkeys(self.agents, 0.0)
        self.terminations = dict.fromkeys(self.agents, False)
        self.truncations = dict.fromkeys(self.agents, False)
        self.infos: dict[str, dict[str, Any]] = {agent: {} for agent in self.agents}
        self._rewarded: str | None = None
        self._skip_agent_selection = None
        self.agent_selection = self.agents[0]
        self._advance()

    def step(self, action: int | None) -> None:
        """Answer the selected robot's conflict with ``action`` and run the fleet to the next conflict."""
        agent = self.agent_selection
        if self.terminations[agent] or self.truncations[agent]:
            self._was_dead_step(action)
            return
        if (
            action is None
            or isinstance(action, bool)
            or not isinstance(action, int | np.integer)
            or not 0 <= action < self._action_space.n
        ):
            raise ValueError(
                f"action={action!r} for {agent} is invalid: must be an integer in [0, {self._action_space.n})"
                f" ({', '.join(self.action_labels)})"
            )
        conflict = self._conflict
        assert conflict is not None
        coordinator = self._coordinator
        state = coordinator.state_of(conflict.robot) if coordinator.features else 0
        self._cumulative_rewards[agent] = 0.0
        if self._rewarded is not None:
            self.rewards[self._rewarded] = 0.0
            self._rewarded = None
        coordinator.answer(conflict, int(action), state)
        self._advance()

    def _advance(self) -> None:
        """Run to the next conflict and select its robot, rewarded for its previous choice; or end the run."""
        conflict = next(self._decisions, None)
        self._conflict = conflict
        if conflict is None:
            for agent in self.agents:
                self.truncations[agent] = True
            self.agent_selection = self.agents[0]
            return
        robot = conflict.robot
        agent = self.possible_agents[robot]
        cost = self._coordinator.previous_cost(robot, conflict.time_s)
        if cost is not None:
            self.rewards[agent] = -cost
            self._cumulative_rewards[agent] += -cost
            self._rewarded = agent
        self._blocked[robot] = conflict.trigger == _kernel.BLOCKED
        self.infos[agent] = {"time_s": conflict.time_s}
        self.agent_selection = agent

    def observe(self, agent: str) -> npt.NDArray[np.float32]:
        """The robot's observation now (fields in ``observation_names``)."""
        sim = self._simulation()
        robot = self._index[agent]
        return self._layout.observe(
            robot,
            fleet=self._views,
            task=None if (task := sim.executor.tasks[robot]) is None else task.kind,
            blocked=bool(self._blocked[robot]),
            since_decision_s=float(sim.fleet.time) - self._coordinator.previous_conflict[robot],
            view=sim.state,
        )

    def state_index(self, agent: str) -> int:
        """The state features' mixed-radix combination now: a built-in learner's state (0 if none)."""
        return self._coordinator.state_of(self._index[agent]) if self._coordinator.features else 0

    # ---- results and pictures
    def summary(self, final_greedy: Mapping[str, int] | None = None) -> dict[str, Any]:
        """The finished run's results record, as ``ei-run`` writes it to ``results.jsonl``.

        The learner fields say ``env``. ``final_greedy`` -- the caller's greedy action per robot, by agent
        name -- fills the record's ``learning.final_greedy`` as a built-in learner's tables would; without
        it that entry is absent, since the environment cannot know the caller's policy.

        Raises:
            RuntimeError: the run has not ended yet.
        """
        sim = self._simulation()
        learner = self._coordinator.learner
        assert isinstance(learner, OutsideLearner)
        if final_greedy is None:
            learner.greedy = lambda robot: 0
            record = sim.summary()
            del record["learning"]["final_greedy"]
        else:
            missing = [agent for agent in self.possible_agents if agent not in final_greedy]
            if missing:
                raise ValueError(f"final_greedy lacks {missing[0]} (it needs every robot's greedy action)")
            learner.greedy = lambda robot: int(final_greedy[self.possible_agents[robot]])
            record = sim.summary()
        learner.greedy = None
        return record

    def render(self) -> npt.NDArray[np.uint8] | None:
        """The warehouse now as an RGB array (``render_mode="rgb_array"``), or None without a render mode."""
        if self.render_mode is None:
            gymnasium.logger.warn("render() called without a render_mode; pass render_mode='rgb_array'")
            return None
        from ei_framework.render import render_frame_rgb, snapshot  # matplotlib only when asked

        return render_frame_rgb(snapshot(self._simulation()))

    def close(self) -> None:
        """Drop the run (nothing else is held: pictures are drawn on a fresh canvas each time)."""
        self._sim = None

    def _simulation(self) -> Simulation:
        if self._sim is None:
            raise RuntimeError("the environment has no run: call reset() first")
        return self._sim
