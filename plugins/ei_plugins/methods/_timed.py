"""What the time-based methods share: the duration parameter and its label.

The paper's methods other than *original* "act for a limited time interval" given in milliseconds
(section 4.1.2), so every one of them validates and prints ``duration_ms`` the same way.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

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

