"""The coordination-method plugin interface: what a robot does when a collision is impending.

A method answers a conflict by installing a *manoeuvre* in the kernel (``fleet.begin_drive``,
``begin_evade``, ``begin_hold``, ``begin_proceed``). When the manoeuvre ends the kernel resumes the robot's
task by itself, so a method never has to remember what the robot was doing.

A method whose answer never depends on Python-side state offers a :class:`Reflex` instead: the kernel then
applies the manoeuvre on its own and Python is not called for that conflict at all, and the default
``respond`` (which learners call) applies the same reflex now, with the kernel's own random draws. Such a
method writes ``reflex`` only; a method whose answer needs Python (state it keeps, a computation the kernel
has no reflex for) overrides ``respond`` and returns no reflex.
"""

from __future__ import annotations

import abc
from typing import Any, ClassVar, NamedTuple

import numpy as np

from ei_framework import _kernel

Reflex = _kernel.Reflex
"""A manoeuvre the kernel can install without asking Python: ``Reflex(kind, duration_s, speed, angle_rad,
spread_rad)`` with ``kind`` one of the ``_kernel.REFLEX_*`` constants; immutable, checked when made."""

wrap_angle = _kernel.wrap_angle
"""An angle wrapped to (-pi, pi], radians: the kernel's own arithmetic, so a heading a method computes in
Python equals, to the last bit, the one the kernel's relative-drive reflex would give."""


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

    @classmethod
    def contract_problem(cls, method: type[CoordinationMethod]) -> str | None:
        """Why ``method`` cannot answer a conflict, or None: it must define ``reflex`` or ``respond``."""
        if method.reflex is CoordinationMethod.reflex and method.respond is CoordinationMethod.respond:
            return "defines neither reflex() nor respond(), so it has no answer to a conflict"
        return None

    def reflex(self, trigger: int) -> Reflex | None:
        """The fixed kernel manoeuvre that answers this trigger, or None if the answer needs Python."""
        return None

    def respond(self, conflict: Conflict) -> None:
        """Install the manoeuvre that handles ``conflict`` (at most one; none lets the task continue).

        By default the method's reflex for the trigger, applied now exactly as the kernel would apply it
        (same heading arithmetic, same random draws), so a run decided here equals one the kernel decides.
        """
        reflex = self.reflex(conflict.trigger)
        if reflex is None:
            raise NotImplementedError(
                f"method {self.plugin_name!r} has no reflex for trigger {conflict.trigger}: "
                "it must override respond()"
            )
        self.fleet.apply_reflex(conflict.robot, reflex, other_kind=conflict.other_kind, other=conflict.other)

    def describe(self) -> str:
        """Short label for tables and plots, e.g. ``repel(200ms)``."""
        return self.plugin_name
