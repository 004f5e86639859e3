"""What the time-based methods share: the duration parameter, its label, and their full-speed reflex.

The paper's methods other than *original* "act for a limited time interval" given in milliseconds
(section 4.1.2), so every one of them validates and prints ``duration_ms`` the same way.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ei_framework import _kernel
from ei_framework.api import Reflex

DEFAULT_DIRECTION_MS = 500.0
"""The paper's arbitrary choice for the absolute and relative direction methods (section 4.3)."""


@dataclass(frozen=True)
class DurationParams:
    """Attributes: duration_ms: how long the manoeuvre lasts, milliseconds."""

    duration_ms: float = 200.0

    def validate(self) -> None:
        """Reject durations the kernel cannot run."""
        check_duration_ms(self.duration_ms)


def check_duration_ms(duration_ms: float) -> None:
    """Reject durations the kernel cannot run or that would make the method a no-op."""
    if not (math.isfinite(duration_ms) and duration_ms > 0.0):
        raise ValueError(f"duration_ms={duration_ms} is invalid: must be finite and > 0 (milliseconds)")


def full_speed(
    fleet: _kernel.Fleet, kind: int, duration_ms: float, angle_rad: float = 0.0, spread_rad: float = 0.0
) -> Reflex:
    """A reflex of ``kind`` at the fleet's top speed for ``duration_ms``: every timed method drives so."""
    return Reflex(
        kind,
        duration_s=duration_ms / 1000.0,
        speed=fleet.params.max_speed,
        angle_rad=angle_rad,
        spread_rad=spread_rad,
    )


def ms_label(duration_ms: float) -> str:
    """``200ms`` for 200.0 and ``12.5ms`` for 12.5: labels stay short in tables and plots."""
    return f"{duration_ms:g}ms"
