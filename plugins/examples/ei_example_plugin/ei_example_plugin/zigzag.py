"""*Zigzag*: back away at an angle off the reverse heading, to the other side at each decision.

Repel backs straight away, so two robots that meet head-on often meet again on the same line. Zigzag
drives ``angle_deg`` off the reverse heading (counter-clockwise first), and each robot switches sides
at its next decision, so repeated encounters fan out. Which side is next is Python state, so the
alternating zigzag has no kernel reflex; the one-sided variant (``alternate=false``) has one.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ei_framework import _kernel
from ei_framework.api import Conflict, CoordinationMethod, Reflex, register_method, wrap_angle


@register_method("zigzag")
class Zigzag(CoordinationMethod):
    """Drive at heading + pi +- angle_deg at full speed for duration_ms, switching sides per decision."""

    @dataclass(frozen=True)
    class Params:
        """Attributes: duration_ms: drive time, ms; angle_deg: off the reverse heading; alternate: switch."""

        duration_ms: float = 200.0
        angle_deg: float = 60.0
        alternate: bool = True

        def validate(self) -> None:
            """A drive the kernel can run, and an offset between straight back (0) and straight on (180)."""
            if not (math.isfinite(self.duration_ms) and self.duration_ms > 0.0):
                raise ValueError(f"duration_ms={self.duration_ms} is invalid: must be finite and > 0")
            if not 0.0 <= self.angle_deg <= 180.0:
                raise ValueError(f"angle_deg={self.angle_deg} is invalid: must be in [0, 180] degrees")

    def __init__(self, *args: object, **kwargs: object) -> None:
        super().__init__(*args, **kwargs)  # type: ignore[arg-type]
        # One instance serves the whole fleet: per-robot state is a list indexed by robot.
        # +1 turns counter-clockwise from the reverse heading, -1 clockwise.
        self.next_side = [1] * self.fleet.robot_count

    @property
    def duration_s(self) -> float:
        """The kernel works in seconds."""
        return self.params.duration_ms / 1000.0

    def turn_rad(self, side: int) -> float:
        """The turn from the current heading for ``side`` (+1 or -1), radians."""
        return math.pi + side * math.radians(self.params.angle_deg)

    def reflex(self, trigger: int) -> Reflex | None:
        """One-sided only: the alternating side lives in Python, so the kernel cannot answer alone."""
        if self.params.alternate:
            return None
        return Reflex(
            _kernel.REFLEX_DRIVE_RELATIVE,
            duration_s=self.duration_s,
            speed=self.fleet.params.max_speed,
            angle_rad=self.turn_rad(1),
        )

    def respond(self, conflict: Conflict) -> None:
        """Drive off the reverse heading on this robot's next side; a blocked robot does the same."""
        robot = conflict.robot
        side = self.next_side[robot]
        if self.params.alternate:
            self.next_side[robot] = -side
        # heading + turn in this order, then wrapped: bit for bit what the reflex computes.
        heading = wrap_angle(float(self.fleet.headings[robot]) + self.turn_rad(side))
        self.fleet.begin_drive(robot, heading, self.fleet.params.max_speed, self.duration_s)

    def describe(self) -> str:
        """E.g. ``zigzag(60deg,200ms)``; the one-sided variant adds ``,one-sided``."""
        label = f"zigzag({self.params.angle_deg:g}deg,{self.params.duration_ms:g}ms"
        return label + (")" if self.params.alternate else ",one-sided)")
