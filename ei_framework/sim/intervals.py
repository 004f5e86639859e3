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

_N_EVENT_KINDS = 1 + max(
    _kernel.ARRIVED,
    _kernel.COMMAND_DONE,
    _kernel.CONFLICT,
    _kernel.BLOCKED,
    _kernel.MANOEUVRE_DONE,
    _kernel.COLLIDED,
)
"""Event kinds are small integers, so (robot, kind) pairs are counted as ``robot * _N_EVENT_KINDS + kind``."""

# Robot, time and kernel action of every decision point and manoeuvre end, sorted by robot, and the indices
# of the decision points that start an episode.
_EventRows = tuple[
    npt.NDArray[np.int64], npt.NDArray[np.float64], npt.NDArray[np.int16], npt.NDArray[np.intp]
]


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
        # Every decision point and manoeuvre end of the run, kept for per-conflict telemetry.
        self._robot: list[npt.NDArray[np.int32]] = []
        self._time: list[npt.NDArray[np.float64]] = []
        self._is_start: list[npt.NDArray[np.bool_]] = []
        self._action: list[npt.NDArray[np.int16]] = []  # the kernel learner's choice, -1 if it did not decide
        # episodes() and episode_actions() share one sort of the whole run's events; record() invalidates it.
        self._starts: _EventRows | None = None

    def record(self, log: npt.NDArray[np.void]) -> None:
        """Account a chunk of drained log (events in time order).

        A chunk holds tens of thousands of events at 1000 robots, so this runs on contiguous copies of the
        fields, counts every (robot, event kind) pair in one bincount and selects with index arrays, which
        are cheaper than boolean masks over the strided log fields.
        """
        if len(log) == 0:
            return
        kind = log["kind"].astype(np.intp)
        robot = log["robot"].astype(np.intp)
        time = np.ascontiguousarray(log["time"])
        n = self.n
        per_kind = np.bincount(robot * _N_EVENT_KINDS + kind, minlength=n * _N_EVENT_KINDS)
        per_kind = per_kind.reshape(n, _N_EVENT_KINDS)
        conflicts = per_kind[:, _kernel.CONFLICT]
        blocked = per_kind[:, _kernel.BLOCKED]
        n_starts = conflicts + blocked
        n_ends = per_kind[:, _kernel.MANOEUVRE_DONE]
        is_start = (kind == _kernel.CONFLICT) | (kind == _kernel.BLOCKED)
        is_end = kind == _kernel.MANOEUVRE_DONE
        starts = np.flatnonzero(is_start)
        ends = np.flatnonzero(is_end)
        start_t = np.bincount(robot.take(starts), weights=time.take(starts), minlength=n)
        end_t = np.bincount(robot.take(ends), weights=time.take(ends), minlength=n)
        self._active += end_t - start_t
        self._passive += start_t - end_t
        balance = n_starts - n_ends + self.in_manoeuvre.astype(np.int64)
        if np.any((balance < 0) | (balance > 1)):
            raise RuntimeError(
                "conflict and manoeuvre-done events do not alternate; a conflict went unhandled"
            )
        self.in_manoeuvre = balance == 1
        self.total_decisions += starts.size
        keep = np.flatnonzero(is_start | is_end)
        self._robot.append(robot.take(keep).astype(np.int32))
        self._time.append(time.take(keep))
        self._is_start.append(is_start.take(keep))
        self._action.append(np.ascontiguousarray(log["action"]).take(keep))
        self._starts = None
        self.conflicts += conflicts
        self.blocked += blocked
        self.conflicts_by_kind += np.bincount(log["other_kind"].take(starts).astype(np.intp), minlength=4)

    def episodes(
        self,
    ) -> tuple[
        npt.NDArray[np.int64], npt.NDArray[np.float64], npt.NDArray[np.float64], npt.NDArray[np.float64]
    ]:
        """Every conflict followed by a next one: (robot, conflict time, active s, passive s), by robot.

        A conflict's passive interval ends at the robot's next conflict, so the last conflict of each robot
        is censored and left out (its cost is never known, exactly as an online learner never sees it).
        """
        robot, time, _, i = self._episode_starts()
        return robot[i], time[i], time[i + 1] - time[i], time[i + 2] - time[i + 1]

    def episode_actions(self) -> npt.NDArray[np.int64]:
        """The kernel learner's action of each episode, aligned with :meth:`episodes` (-1: not its choice)."""
        _, _, action, i = self._episode_starts()
        return action[i].astype(np.int64)

    def _episode_starts(self) -> _EventRows:
        """Events sorted by robot (stably, so in time order per robot) and the indices of episode starts."""
        if self._starts is None:
            self._starts = self._sorted_episode_starts()
        return self._starts

    def _sorted_episode_starts(self) -> _EventRows:
        if not self._robot:
            return (
                np.zeros(0, dtype=np.int64),
                np.zeros(0),
                np.zeros(0, dtype=np.int16),
                np.zeros(0, dtype=np.intp),
            )
        robot = np.concatenate(self._robot).astype(np.int64)
        time = np.concatenate(self._time)
        start = np.concatenate(self._is_start)
        action = np.concatenate(self._action)
        # A stable sort of 16-bit keys is numpy's radix sort, linear in the hundreds of thousands of events.
        keys = robot.astype(np.int16) if self.n <= np.iinfo(np.int16).max else robot
        order = np.argsort(keys, kind="stable")
        robot, time, start, action = robot[order], time[order], start[order], action[order]
        i = np.flatnonzero(start[:-2] & ~start[1:-1] & start[2:])
        same = (robot[i] == robot[i + 1]) & (robot[i] == robot[i + 2])
        return robot, time, action, i[same]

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
