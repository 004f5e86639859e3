"""*Noise* (Balch and Arkin, paper section 2): back away with random directional noise for a fixed time.

At each conflict the robot drives at full speed along the reverse of its heading turned by an angle drawn
uniformly from [-spread, +spread] (``spread_deg``, default 45 degrees: wide enough that two robots backing
out of a head-on conflict usually part sideways, narrow enough that they still back *away*). A blocked
robot does the same, relative to the heading it got stuck on.

The noise is drawn from the kernel's generator in both paths: the reflex draws it when the kernel applies
it, and ``respond`` (the default: the reflex applied now) has the kernel draw it too, so a run with reflexes
and one decided in Python are identical, and a fixed noise method never leaves the kernel.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ei_framework import _kernel
from ei_framework.api import CoordinationMethod, Reflex, register_method
from ei_plugins.methods._timed import check_duration_ms, full_speed, ms_label

DEFAULT_SPREAD_DEG = 45.0


@register_method("noise")
class Noise(CoordinationMethod):
    """Drive along heading + pi + U(-spread, spread) at full speed for ``duration_ms``."""

    @dataclass(frozen=True)
    class Params:
        """Attributes.

        duration_ms: How long to back away, milliseconds.
        spread_deg: Half-width of the uniform directional noise, degrees, in [0, 180].
        """

        duration_ms: float = 200.0
        spread_deg: float = DEFAULT_SPREAD_DEG

        def validate(self) -> None:
            """Reject durations the kernel cannot run and spreads wider than the full circle."""
            check_duration_ms(self.duration_ms)
            if not 0.0 <= self.spread_deg <= 180.0:
                raise ValueError(f"spread_deg={self.spread_deg} is invalid: must be in [0, 180] (degrees)")

    def reflex(self, trigger: int) -> Reflex | None:
        """Reverse heading plus uniform noise within the spread, drawn by the kernel."""
        spread_rad = math.radians(self.params.spread_deg)
        return full_speed(
            self.fleet, _kernel.REFLEX_DRIVE_RELATIVE, self.params.duration_ms, math.pi, spread_rad
        )

    def describe(self) -> str:
        """E.g. ``noise(500ms)``; a non-default spread is named: ``noise(500ms,30deg)``."""
        if self.params.spread_deg == DEFAULT_SPREAD_DEG:
            return f"noise({ms_label(self.params.duration_ms)})"
        return f"noise({ms_label(self.params.duration_ms)},{self.params.spread_deg:g}deg)"
