"""What the time-based methods share: the duration parameter, its label, and kernel-exact heading arithmetic.

The paper's methods other than *original* "act for a limited time interval" given in milliseconds
(section 4.1.2), so every one of them validates and prints ``duration_ms`` the same way.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ei_framework import _kernel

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


def ms_label(duration_ms: float) -> str:
    """``200ms`` for 200.0 and ``12.5ms`` for 12.5: labels stay short in tables and plots."""
    return f"{duration_ms:g}ms"


def wrap_angle(angle_rad: float) -> float:
    """``angle_rad`` wrapped to (-pi, pi], bit for bit as the kernel's relative-drive reflex wraps it.

    ``respond`` and the reflex must produce the same heading to the last bit, or reflex and Python runs
    drift apart; ``math.remainder`` is the IEEE remainder, as is the kernel's ``std::remainder``.
    """
    wrapped = math.remainder(angle_rad, 2.0 * math.pi)
    if wrapped <= -math.pi:
        wrapped += 2.0 * math.pi
    return wrapped


def drive_relative(fleet: _kernel.Fleet, robot: int, turn_rad: float, duration_s: float) -> None:
    """Drive at full speed along the current heading turned by ``turn_rad``.

    The heading is formed and wrapped as the kernel's ``REFLEX_DRIVE_RELATIVE`` does, so a call reproduces
    that reflex exactly.
    """
    heading = float(fleet.headings[robot]) + turn_rad
    fleet.begin_drive(robot, wrap_angle(heading), fleet.params.max_speed, duration_s)
