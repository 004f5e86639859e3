"""Active and passive intervals per robot (paper section 3), accumulated from the kernel's event log.

Active = from a conflict (or blocked) event until the manoeuvre that handles it is done; passive = from
then until the next conflict. The start of a run counts as a resume, so the time before a robot's first
conflict is passive. These are what the Effectiveness Index is made of.

The log is processed in bulk with numpy: interval sums telescope (an interval's length is its end time
minus its start time), so adding every end time and subtracting every start time gives the sums without
pairing events one by one; intervals still open are closed at the reading time.

Episodes (a conflict, its manoeuvre's end, the robot's next conflict) are found chunk by chunk and handed
to a listener as they complete, so memory stays flat over any run length: between chunks only each robot's
last two decision or manoeuvre-end events are kept, the ones a later chunk may complete.
"""

from __future__ import annotations

import math
from collections.abc import Callable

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

EpisodeListener = Callable[
    [
        npt.NDArray[np.int64],
        npt.NDArray[np.float64],
        npt.NDArray[np.float64],
        npt.NDArray[np.float64],
        npt.NDArray[np.int16],
        float,
    ],
    None,
]
"""Receives the episodes completed by one chunk: (robot, conflict time, active s, passive s, kernel action),
sorted by robot and in time order per robot, and the time before which no further episode can start."""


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
        # Each robot's last two decision points or manoeuvre ends: the start of an episode still open.
        self._tail_robot = np.zeros(0, dtype=np.int64)
        self._tail_time = np.zeros(0)
        self._tail_start = np.zeros(0, dtype=bool)
        self._tail_action = np.zeros(0, dtype=np.int16)
        self._last_time = -math.inf
        self.on_episodes: EpisodeListener | None = None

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
        self._last_time = float(time[-1])
        self._complete_episodes(
            robot.take(keep).astype(np.int64),
            time.take(keep),
            is_start.take(keep),
            np.ascontiguousarray(log["action"]).take(keep),
        )
        self.conflicts += conflicts
        self.blocked += blocked
        self.conflicts_by_kind += np.bincount(log["other_kind"].take(starts).astype(np.intp), minlength=4)

    def _complete_episodes(
        self,
        robot: npt.NDArray[np.int64],
        time: npt.NDArray[np.float64],
        start: npt.NDArray[np.bool_],
        action: npt.NDArray[np.int16],
    ) -> None:
        """Find the episodes this chunk completes, hand them on, keep each robot's last two events.

        An episode is three consecutive events of one robot: a decision point, a manoeuvre end, a decision
        point. Its active time runs from the first to the second, its passive time from the second to the
        third; the last conflict of each robot is censored (its cost is never known, exactly as an online
        learner never sees it). Each episode is found once: when its third event arrives, the first two
        are in this chunk or in the kept tail.
        """
        robot = np.concatenate((self._tail_robot, robot))
        time = np.concatenate((self._tail_time, time))
        start = np.concatenate((self._tail_start, start))
        action = np.concatenate((self._tail_action, action))
        # A stable sort keeps each robot's events in time order (the tail's first); on 16-bit keys it is
        # numpy's radix sort, linear in the tens of thousands of events of a chunk.
        keys = robot.astype(np.int16) if self.n <= np.iinfo(np.int16).max else robot
        order = np.argsort(keys, kind="stable")
        robot, time, start, action = robot[order], time[order], start[order], action[order]
        i = np.flatnonzero(start[:-2] & ~start[1:-1] & start[2:])
        i = i[(robot[i] == robot[i + 1]) & (robot[i] == robot[i + 2])]
        tail = np.ones(len(robot), dtype=bool)
        tail[:-2] = robot[:-2] != robot[2:]  # the last two events of each robot
        self._tail_robot, self._tail_time = robot[tail], time[tail]
        self._tail_start, self._tail_action = start[tail], action[tail]
        if self.on_episodes is not None:
            open_starts = self._tail_time[self._tail_start]
            settled = min(self._last_time, float(open_starts.min()) if open_starts.size else math.inf)
            active, passive = time[i + 1] - time[i], time[i + 2] - time[i + 1]
            self.on_episodes(robot[i], time[i], active, passive, action[i], settled)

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
