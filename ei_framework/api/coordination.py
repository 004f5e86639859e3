"""The coordination-method plugin interface: what a robot does when a collision is impending.

A method answers a conflict by installing a *manoeuvre* in the kernel (``fleet.begin_drive``,
``begin_evade``, ``begin_hold``, ``begin_proceed``). When the manoeuvre ends the kernel resumes the robot's
task by itself, so a method never has to remember what the robot was doing.

A method whose answer never depends on Python-side state may also offer a :class:`Reflex`: the kernel then
applies the manoeuvre on its own and Python is not called for that conflict at all. That is only a speed-up;
``respond`` must do the same thing, because learners call ``respond``.
"""

from __future__ import annotations

import abc
from dataclasses import dataclass
from typing import Any, ClassVar, NamedTuple

import numpy as np

from ei_framework import _kernel


@dataclass(frozen=True)
class Reflex:
    """A manoeuvre the kernel can install without asking Python (see ``Fleet.set_reflex``)."""

    kind: int
    duration_s: float = 0.0
    speed: float = 0.0
    angle_rad: float = 0.0
    spread_rad: float = 0.0


class Conflict(NamedTuple):
    """One coordination decision point, as the kernel reported it (a tuple: made once per conflict)."""

    time_s: float
    robot: int
    trigger: int  # _kernel.CONFLICT (forward-cone test) or _kernel.BLOCKED (stuck rule)
    other_kind: int  # _kernel.ROBOT, BUCKET, WALL or NONE
    other: int  # index of the robot, bucket or wall met, or -1

    @property
    def is_blocked(self) -> bool:
        """Stuck-rule triggers carry no obstacle; methods that steer by the obstacle need to know."""
        return self.trigger == _kernel.BLOCKED


class CoordinationMethod(abc.ABC):
    """Base of every coordination method.

    Subclasses declare ``Params`` (a dataclass) and register with ``@register_method("name")``. One instance
    serves every robot, so per-robot state belongs in arrays indexed by robot.
    """

    Params: ClassVar[type]
    plugin_name: ClassVar[str]

    def __init__(self, params: Any, fleet: _kernel.Fleet, rng: np.random.Generator) -> None:
        self.params = params
        self.fleet = fleet
        self.rng = rng

    def reflex(self, trigger: int) -> Reflex | None:
        """The fixed kernel manoeuvre equivalent to ``respond`` for this trigger, or None if there is none."""
        return None

    @abc.abstractmethod
    def respond(self, conflict: Conflict) -> None:
        """Install the manoeuvre that handles ``conflict`` (at most one; none lets the task continue)."""

    def describe(self) -> str:
        """Short label for tables and plots, e.g. ``repel(200ms)``."""
        return self.plugin_name
