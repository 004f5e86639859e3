"""*Aggression* (Vaughan et al., random version; paper section 2): the more aggressive robot goes on.

Each robot draws a fresh aggression value, uniform in [0, 1), at each of its own conflicts; the other
robot's value is the one it drew most recently (it is drawn now if that robot never had a conflict, and
kept as its most recent draw). The robot whose conflict it is then

* proceeds -- its task continues with the conflict test off for ``duration_ms`` -- if its value is
  higher, or equal and its index is lower (the tie rule: one of the two must yield, and robot indices
  give both robots the same answer). The stuck rule stays on: a proceeding robot that gets stuck ends
  its proceed and decides again;
* otherwise backs away, opposite to its heading at full speed for ``duration_ms`` (as *repel*).

Buckets and walls have no aggression, so against them, and when blocked (no obstacle), the robot backs
away. Each robot decides only for itself: the other robot meets its own conflict (usually the next
step, as it faces this one) and answers it with its own method, so the interval books of both stay
paired and a learner may give the two robots different methods.

The kernel holds the aggression values and draws them (reflex ``REFLEX_AGGRESSION``); ``respond`` (the
default: the reflex applied now, against the obstacle the conflict names) has the kernel decide too, so a
fixed aggression run never leaves the kernel and a run decided in Python (by a learner) is identical draw
for draw.
"""

from __future__ import annotations

import numpy as np

from ei_framework import _kernel
from ei_framework.api import CoordinationMethod, Reflex, register_method
from ei_plugins.methods._timed import DurationParams, full_speed, ms_label


@register_method("aggression")
class Aggression(CoordinationMethod):
    """Proceed against a less aggressive robot, back away from anything else."""

    Params = DurationParams  # duration_ms: how long to proceed or back away, milliseconds.

    @property
    def aggression(self) -> np.ndarray:
        """Every robot's latest aggression draw (NaN before its first), held by the kernel."""
        return self.fleet.aggression

    def reflex(self, trigger: int) -> Reflex | None:
        """The kernel's aggression rule, backing away at full speed when it yields."""
        return full_speed(self.fleet, _kernel.REFLEX_AGGRESSION, self.params.duration_ms)

    def describe(self) -> str:
        """E.g. ``aggression(2000ms)``."""
        return f"aggression({ms_label(self.params.duration_ms)})"
