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

There is no kernel reflex: the answer depends on the aggression values, which live in Python.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ei_framework import _kernel
from ei_framework.api import Conflict, CoordinationMethod, register_method
from ei_plugins.methods._timed import DurationParams, drive_relative, ms_label


@register_method("aggression")
class Aggression(CoordinationMethod):
    """Proceed against a less aggressive robot, back away from anything else."""

    Params = DurationParams  # duration_ms: how long to proceed or back away, milliseconds.

    def __init__(self, params: Any, fleet: _kernel.Fleet, rng: np.random.Generator) -> None:
        super().__init__(params, fleet, rng)
        # NaN = no draw yet; a robot gets a value at its first conflict or when first met.
        self.aggression = np.full(fleet.robot_count, math.nan)

    def proceeds(self, robot: int, other: int) -> bool:
        """Draw ``robot``'s value (and ``other``'s if it has none); True if ``robot`` is the one to go on."""
        mine = float(self.rng.random())
        self.aggression[robot] = mine
        theirs = float(self.aggression[other])
        if math.isnan(theirs):
            theirs = float(self.rng.random())
            self.aggression[other] = theirs
        return mine > theirs or (mine == theirs and robot < other)

    def respond(self, conflict: Conflict) -> None:
        """Proceed or back away, see the module docstring."""
        robot = conflict.robot
        duration_s = self.params.duration_ms / 1000.0
        against_robot = conflict.trigger == _kernel.CONFLICT and conflict.other_kind == _kernel.ROBOT
        if against_robot and self.proceeds(robot, conflict.other):
            self.fleet.begin_proceed(robot, duration_s)
        else:
            drive_relative(self.fleet, robot, math.pi, duration_s)

    def describe(self) -> str:
        """E.g. ``aggression(2000ms)``."""
        return f"aggression({ms_label(self.params.duration_ms)})"
