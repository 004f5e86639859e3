"""Time each robot spends per task kind and per step kind, accumulated at the events that change them."""

from __future__ import annotations

from collections import defaultdict
from enum import Enum


class TimeShares:
    """Seconds per (task kind) and per (step kind), summed over robots, counted from ``since``."""

    def __init__(self, n_robots: int, since: float = 0.0) -> None:
        self._task: list[tuple[Enum | None, float]] = [(None, since)] * n_robots
        self._step: list[tuple[Enum | None, float]] = [(None, since)] * n_robots
        # Keyed by the kind itself: an enum's ``.value`` is a descriptor call, too slow for every event.
        self.task_seconds: defaultdict[Enum, float] = defaultdict(float)
        self.step_seconds: defaultdict[Enum, float] = defaultdict(float)

    def task_started(self, robot: int, kind: Enum, now: float) -> None:
        """Close the robot's previous task interval and open one of ``kind``."""
        previous, since = self._task[robot]
        if previous is not None:
            self.task_seconds[previous] += now - since
        self._task[robot] = (kind, now)

    def step_started(self, robot: int, kind: Enum, now: float) -> None:
        """Close the robot's previous step interval and open one of ``kind``."""
        previous, since = self._step[robot]
        if previous is not None:
            self.step_seconds[previous] += now - since
        self._step[robot] = (kind, now)

    def restart(self, now: float) -> None:
        """Forget everything before ``now`` (the start of the measurement window); keep open intervals."""
        self.close(now)
        self.task_seconds.clear()
        self.step_seconds.clear()

    def close(self, now: float) -> None:
        """Account the open intervals up to ``now`` and reopen them there."""
        for robot, (kind, _) in enumerate(self._task):
            if kind is not None:
                self.task_started(robot, kind, now)
        for robot, (kind, _) in enumerate(self._step):
            if kind is not None:
                self.step_started(robot, kind, now)

    def shares(self) -> dict[str, dict[str, float]]:
        """Fractions of the accounted robot-time, per task kind and per step kind."""
        out: dict[str, dict[str, float]] = {}
        for name, table in (("task", self.task_seconds), ("step", self.step_seconds)):
            total = sum(table.values())
            by_name = sorted((kind.value, seconds) for kind, seconds in table.items())
            out[name] = {k: (v / total if total > 0 else 0.0) for k, v in by_name}
        return out
