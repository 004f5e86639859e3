"""Fixed-direction methods (paper section 4.3): on a conflict, drive one way for a fixed time.

Absolute directions (*north*, *east*, *south*, *west*) ignore the robot's heading: north is +y, east +x.
Relative directions (*left*, *right*, *forward*, *back*) turn the current heading: left is +90 degrees
(counter-clockwise, as headings grow), back is +180. The paper fixes their parameter at 500 ms. A blocked
robot drives the same way as on a conflict: the direction needs no obstacle, and a blocked robot still
has the heading it got stuck on.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

from ei_framework import _kernel
from ei_framework.api import CoordinationMethod, Reflex, register_method
from ei_plugins.methods._timed import DEFAULT_DIRECTION_MS, check_duration_ms, full_speed, ms_label


@dataclass(frozen=True)
class DirectionParams:
    """Attributes: duration_ms: how long to drive the direction, milliseconds (paper: 500)."""

    duration_ms: float = DEFAULT_DIRECTION_MS

    def validate(self) -> None:
        """Reject durations the kernel cannot run."""
        check_duration_ms(self.duration_ms)


class _Direction(CoordinationMethod):
    """Shared label and duration; subclasses say which way."""

    Params = DirectionParams

    def describe(self) -> str:
        """E.g. ``north(500ms)``."""
        return f"{self.plugin_name}({ms_label(self.params.duration_ms)})"


class AbsoluteDirection(_Direction):
    """Drive along the map bearing ``heading_rad`` at full speed."""

    heading_rad: ClassVar[float]

    def reflex(self, trigger: int) -> Reflex | None:
        """A fixed bearing needs nothing from Python."""
        return full_speed(
            self.fleet, _kernel.REFLEX_DRIVE_ABSOLUTE, self.params.duration_ms, self.heading_rad
        )


class RelativeDirection(_Direction):
    """Drive along the current heading turned by ``turn_rad`` at full speed."""

    turn_rad: ClassVar[float]

    def reflex(self, trigger: int) -> Reflex | None:
        """The turn is relative to the heading, which the kernel knows."""
        return full_speed(self.fleet, _kernel.REFLEX_DRIVE_RELATIVE, self.params.duration_ms, self.turn_rad)


@register_method("north")
class North(AbsoluteDirection):
    """+y."""

    heading_rad = math.pi / 2


@register_method("east")
class East(AbsoluteDirection):
    """+x."""

    heading_rad = 0.0


@register_method("south")
class South(AbsoluteDirection):
    """-y."""

    heading_rad = -math.pi / 2


@register_method("west")
class West(AbsoluteDirection):
    """-x."""

    heading_rad = math.pi


@register_method("left")
class Left(RelativeDirection):
    """Heading + 90 degrees."""

    turn_rad = math.pi / 2


@register_method("right")
class Right(RelativeDirection):
    """Heading - 90 degrees."""

    turn_rad = -math.pi / 2


@register_method("forward")
class Forward(RelativeDirection):
    """The current heading, at full speed: pushes on for the duration."""

    turn_rad = 0.0


@register_method("back")
class Back(RelativeDirection):
    """Heading + 180 degrees; *repel* with the paper's 500 ms default of the direction methods."""

    turn_rad = math.pi
