"""*Best evade* (paper sections 2 and 4.1.2): the simulator's gap-seeking direction, driven for a fixed time.

Unlike *original*, which keeps re-seeking the gap and leaves evade at random, this method turns once to
the best gap (reference section 8: the bisector of the cheapest angular gap between neighbours and
walls) and drives it blindly at full speed for ``duration_ms``; then the task resumes. A blocked robot
does the same: gap seeking needs no obstacle, only the neighbourhood (with no neighbour at all it keeps
its current heading, as the reference does).
"""

from __future__ import annotations

from ei_framework import _kernel
from ei_framework.api import CoordinationMethod, Reflex, register_method
from ei_plugins.methods._timed import DurationParams, full_speed, ms_label


@register_method("best_evade")
class BestEvade(CoordinationMethod):
    """Drive along ``fleet.best_evade_heading`` at full speed for ``duration_ms``."""

    Params = DurationParams  # duration_ms: how long to drive the gap direction, milliseconds.

    def reflex(self, trigger: int) -> Reflex | None:
        """The kernel computes the same gap direction itself, so no Python state is involved."""
        return full_speed(self.fleet, _kernel.REFLEX_DRIVE_BEST_EVADE, self.params.duration_ms)

    def describe(self) -> str:
        """E.g. ``best_evade(200ms)``."""
        return f"best_evade({ms_label(self.params.duration_ms)})"
