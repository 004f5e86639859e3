"""Active and passive intervals per robot (paper section 3), accumulated from the kernel's event log.

Active = from a conflict (or blocked) event until the manoeuvre that handles it is done; passive = from
then until the next conflict. The start of a run counts as a resume, so the time before a robot's first
conflict is passive. These are what the Effectiveness Index is made of.

The log is processed in bulk with numpy: interval sums telescope (an interval's length is its end time
minus its start time), so adding every end time and subtracting every start time gives the sums without
pairing events one by one; intervals still open are closed at the reading time.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from ei_framework import _kernel


class IntervalBook:
    """Per-robot active and passive seconds and conflict counts since ``restart``."""

    def __init__(self, n_robots: int, now: float = 0.0) -> None:
        self.n = n_robots
        self.in_manoeuvre = np.zeros(n_robots, dtype=bool)
        self._active = np.zeros(n_robots)
        self._passive = np.full(n_robots, -now)
        self.conflicts = np.zeros(n_robots, dtype=np.int64)
        self.blocked = np.zeros(n_robots, dtype=np.int64)
        self.conflicts_by_kind = np.zeros(4, dtype=np.int64)  # indexed by other_kind (NONE..WALL)
        self.total_decisions = 0  # conflicts + blocked over the whole run, never restarted

    def record(self, log: npt.NDArray[np.void]) -> None:
        """Account a chunk of drained log (events in time order)."""
        if len(log) == 0:
            return
        kind = log["kind"]
        robot = log["robot"]
        time = log["time"]
        starts = (kind == _kernel.CONFLICT) | (kind == _kernel.BLOCKED)
        ends = kind == _kernel.MANOEUVRE_DONE
        n = self.n
        start_t = np.bincount(robot[starts], weights=time[starts], minlength=n)
        end_t = np.bincount(robot[ends], weights=time[ends], minlength=n)
        n_starts = np.bincount(robot[starts], minlength=n)
        n_ends = np.bincount(robot[ends], minlength=n)
        self._active += end_t - start_t
        self._passive += start_t - end_t
        balance = n_starts - n_ends + self.in_manoeuvre.astype(np.int64)
        if np.any((balance < 0) | (balance > 1)):
            raise RuntimeError(
                "conflict and manoeuvre-done events do not alternate; a conflict went unhandled"
            )
        self.in_manoeuvre = balance == 1
        self.total_decisions += int(np.count_nonzero(starts))
        self.conflicts += np.bincount(robot[kind == _kernel.CONFLICT], minlength=n)
        self.blocked += np.bincount(robot[kind == _kernel.BLOCKED], minlength=n)
        self.conflicts_by_kind += np.bincount(log["other_kind"][starts].astype(np.int64), minlength=4)

    def active_seconds(self, now: float) -> npt.NDArray[np.float64]:
        """Per-robot active seconds, counting open manoeuvres up to ``now``."""
        return self._active + np.where(self.in_manoeuvre, now, 0.0)

    def passive_seconds(self, now: float) -> npt.NDArray[np.float64]:
        """Per-robot passive seconds, counting open passive intervals up to ``now``."""
        return self._passive + np.where(self.in_manoeuvre, 0.0, now)

    def restart(self, now: float) -> None:
        """Forget everything before ``now`` (start of the measurement window); open intervals continue."""
        self._active = np.where(self.in_manoeuvre, -now, 0.0)
        self._passive = np.where(self.in_manoeuvre, 0.0, -now)
        self.conflicts[:] = 0
        self.blocked[:] = 0
        self.conflicts_by_kind[:] = 0
