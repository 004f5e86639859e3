"""*Repel* (Rosenfeld et al., paper section 2): back away from the impending collision for a fixed time.

"Repel with a parameter 200 milliseconds, given a conflict, will go back for 200 milliseconds" (paper
section 4.1.2). Back means opposite to the current heading, which at a conflict points roughly at the
obstacle (it lies inside the forward cone). A blocked robot has no obstacle but still a heading, so it
backs away the same way: it was driving along that heading when it got stuck.
"""

from __future__ import annotations

import math

from ei_framework import _kernel
from ei_framework.api import CoordinationMethod, Reflex, register_method
from ei_plugins.methods._timed import DurationParams, full_speed, ms_label


@register_method("repel")
class Repel(CoordinationMethod):
    """Drive backwards (heading + pi) at full speed for ``duration_ms``, on conflicts and when blocked."""

    Params = DurationParams  # duration_ms: how long to back away, milliseconds.

    def reflex(self, trigger: int) -> Reflex | None:
        """The answer depends only on the robot's heading, which the kernel knows."""
        return full_speed(
            self.fleet, _kernel.REFLEX_DRIVE_RELATIVE, self.params.duration_ms, angle_rad=math.pi
        )

    def describe(self) -> str:
        """E.g. ``repel(200ms)``."""
        return f"repel({ms_label(self.params.duration_ms)})"
