"""The learning plugin interfaces: learners, rewards and state features (paper sections 3 and 4).

Vocabulary. An *action* is one configured coordination method (say ``repel`` at 200 ms); an *action set*
is the list a learner chooses from, grouped into *classes* by method name (the hierarchical learner
chooses a class, then a member). A *reward* turns the robot's own active and passive intervals into a
number; the Effectiveness Index is a cost (lower is better), so every learner here *minimises* it:
``choose`` prefers the smallest Q value and the multi-state bootstrap uses the smallest next-state Q.

Learners are independent per robot -- no robot sees another's table -- but one learner object serves the
whole fleet with per-robot arrays, because Python objects per robot would cost more than the learning.

Optional kernel backend. A learner, a reward and a state feature may each describe themselves in the
kernel's terms (``kernel_program``, ``kernel_reward``, ``kernel_feature``; all None by default). When the
learner, the reward, every feature and every action (a reflex for both triggers) have such a description,
the core lets the kernel decide every conflict itself, without a Python call; the Python classes stay the
reference those descriptions must match exactly, and every plugin without one keeps the Python path.
"""

from __future__ import annotations

import abc
import enum
import random
from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any, ClassVar, Protocol

import numpy as np
import numpy.typing as npt

from ei_framework.api.errors import ConfigError
from ei_framework.api.view import StateView
from ei_framework.world.config import WorldConfig


@dataclass(frozen=True)
class ActionSet:
    """Labels of the actions and their grouping into method classes (in first-appearance order)."""

    labels: tuple[str, ...]
    class_of: tuple[int, ...]  # per action: index into classes
    classes: tuple[str, ...]

    @property
    def size(self) -> int:
        """Number of actions."""
        return len(self.labels)

    def members(self, cls: int) -> list[int]:
        """Action indices of one class, in set order."""
        return [a for a, c in enumerate(self.class_of) if c == cls]

    @classmethod
    def of(cls, actions: Iterable[tuple[str, str]]) -> ActionSet:
        """The set of ``(class name, label)`` pairs, in order; the core passes (plugin name, ``describe()``).

        Raises:
            ConfigError: A label appears twice: a learner could not tell those actions apart.
        """
        classes: list[str] = []
        class_of: list[int] = []
        labels: list[str] = []
        for name, label in actions:
            if name not in classes:
                classes.append(name)
            class_of.append(classes.index(name))
            labels.append(label)
        if len(set(labels)) != len(labels):
            duplicates = sorted({label for label in labels if labels.count(label) > 1})
            raise ConfigError(f"actions: the action set lists {', '.join(duplicates)} more than once")
        return cls(tuple(labels), tuple(class_of), tuple(classes))


class RandomDraws(Protocol):
    """What a learner draws: ``random.Random`` and ``_kernel.Random`` both qualify."""

    def random(self) -> float:
        """Uniform in [0, 1)."""
        ...

    def randrange(self, n: int, /) -> int:
        """Uniform in 0 .. n-1."""
        ...


class RandomSource(Protocol):
    """A generator class, called with a seed: ``random.Random`` or ``_kernel.Random``."""

    def __call__(self, seed: int, /) -> RandomDraws:
        """A generator seeded with ``seed``."""
        ...


@dataclass(frozen=True)
class KernelQ:
    """The kernel's tabular EI Q-learner, configured: returned by a learner that is exactly this rule.

    Stateless: Q(a) <- Q(a) + rho (R - Q(a)); multistate: Q(s,a) <- Q(s,a) + rho (R + gamma min Q(s') -
    Q(s,a)); tables start at 0 and rows exist once visited; the choice is epsilon-greedy on the smallest Q
    with the draws of ``epsilon_greedy_min`` (one ``random()`` against epsilon, then one ``randrange``
    over all actions, or over the tied minima only if there are several), from the learner's own
    ``random_source(seed)``: ``_kernel.Random`` or the standard library's ``random.Random``, which the kernel
    reproduces (a learner with any other source keeps the Python path); ``greedy_action`` is the smallest Q,
    first on ties.

    Hierarchical (``classes`` non-empty, stateless only): per robot a class row beside the action row; the
    choice is that epsilon-greedy draw over the classes' Q, then over the chosen class's members (actions
    in set order), and one cost updates both the class's Q and the action's; ``greedy_action`` is the best
    class's best member, first on ties at both levels.
    """

    multistate: bool
    rho: float
    epsilon: float
    gamma: float = 0.0
    seed: int = 0
    #: Per action its class index (``ActionSet.class_of``) for the hierarchical rule; empty: flat.
    classes: tuple[int, ...] = ()


class KernelReward(enum.Enum):
    """Rewards the kernel computes itself, from the same intervals as the Coordinator."""

    EFFECTIVENESS_INDEX = "ei"  # I_a / (I_a + I_p), 1 when both are 0


@dataclass(frozen=True)
class KernelPosition:
    """Cell ``row * x_cells + column`` of a grid over a ``width`` x ``height`` map, clamped (position.py)."""

    x_cells: int
    y_cells: int
    width: float
    height: float


@dataclass(frozen=True)
class KernelHeading:
    """Heading bin, bin 0 from -pi, ``bins`` bins over the circle (heading.py)."""

    bins: int


@dataclass(frozen=True)
class KernelTask:
    """A value that changes only when the robot's task does: the core pushes ``observe`` at each change."""

    values: int


KernelFeature = KernelPosition | KernelHeading | KernelTask


class Learner(abc.ABC):
    """Chooses an action per conflict and learns from the reward of the previous one (per robot)."""

    Params: ClassVar[type]
    plugin_name: ClassVar[str]
    #: Whether choose/update look at the state; stateless learners let the core skip computing it.
    uses_state: ClassVar[bool] = False
    #: The generator ``self.random`` is made of, from ``self.seed``. Per-conflict draws are cheap from the
    #: standard library's; a learner with a ``kernel_program`` names ``_kernel.Random``, the kernel
    #: learner's own, so that deciding in Python or in the kernel draws the same numbers.
    random_source: ClassVar[RandomSource] = random.Random

    def __init__(
        self, params: Any, actions: ActionSet, n_robots: int, n_states: int, rng: np.random.Generator
    ) -> None:
        self.params = params
        self.actions = actions
        self.n_robots = n_robots
        self.n_states = n_states
        self.rng = rng
        # Seeded from ``rng``, so the run stays reproducible from its seed; a kernel backend gets the seed.
        self.seed = int(rng.integers(2**63))
        self.random: RandomDraws = type(self).random_source(self.seed)

    @property
    def constant_action(self) -> int | None:
        """The action this learner always picks, if it never varies (then the kernel may act alone)."""
        return None

    @abc.abstractmethod
    def choose(self, robot: int, state: int) -> int:
        """The action robot ``robot`` takes at a conflict observed in ``state``."""

    @abc.abstractmethod
    def update(self, robot: int, action: int, cost: float, state: int, next_state: int) -> None:
        """Learn that ``action`` taken in ``state`` cost ``cost``; the robot is now in ``next_state``."""

    def greedy_action(self, robot: int, state: int) -> int:
        """The action the robot would take without exploring (for telemetry)."""
        return self.choose(robot, state)

    def greedy_member(self, robot: int, cls: int) -> int | None:
        """The action of class ``cls`` the robot would use now, for a learner that picks a member per class.

        The telemetry reports, per class, the member most robots would use (the paper fixes a method's
        parameter from it). None, the default, means the learner does not choose within classes.
        """
        return None

    def kernel_program(self) -> KernelQ | None:
        """This learner in the kernel's terms, or None (the default): then every decision calls Python."""
        return None


class Reward(abc.ABC):
    """Turns one conflict's intervals into the cost a learner minimises."""

    Params: ClassVar[type]
    plugin_name: ClassVar[str]

    def __init__(self, params: Any) -> None:
        self.params = params

    @abc.abstractmethod
    def cost(self, active_s: float, passive_s: float) -> float:
        """Cost of the method used at a conflict: ``active_s`` coordinating, then ``passive_s`` on task."""

    def costs(
        self, active_s: npt.NDArray[np.float64], passive_s: npt.NDArray[np.float64]
    ) -> npt.NDArray[np.float64]:
        """``cost`` of every episode of a run at once, for the telemetry (tens of thousands per run).

        The default calls ``cost`` per episode; a reward with a closed form may override it with array
        arithmetic that gives the same numbers.
        """
        return np.array([self.cost(a, p) for a, p in zip(active_s.tolist(), passive_s.tolist(), strict=True)])

    def kernel_reward(self) -> KernelReward | None:
        """The kernel reward equal to ``cost``, or None (the default: only Python can compute it)."""
        return None


class StateFeature(abc.ABC):
    """One discrete factor of a learner's state (position cell, heading bin, task...)."""

    Params: ClassVar[type]
    plugin_name: ClassVar[str]

    def __init__(self, params: Any, world: WorldConfig) -> None:
        self.params = params
        self.world = world

    @property
    @abc.abstractmethod
    def size(self) -> int:
        """Number of values the feature takes (0 .. size-1)."""

    @abc.abstractmethod
    def observe(self, robot: int, view: StateView) -> int:
        """The feature's value for ``robot`` now, read from ``view`` (all a feature sees of the run)."""

    def kernel_feature(self) -> KernelFeature | None:
        """The kernel feature equal to ``observe``, or None (the default: only Python can observe it)."""
        return None
