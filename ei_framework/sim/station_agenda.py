"""When each station next changes state by itself, kept in a heap so the loop never scans every station.

The simulation loop needs the earliest station event after every kernel event, and at a wake-up the
stations that are due. Scanning all stations for both would cost O(stations) per event, while on a large
map only a few of the hundreds of stations are busy at a time. A station's clock changes only when a robot
files a request there or when it is advanced, so those two moments push its new time; entries a later
change made obsolete stay in the heap and are dropped when they surface.
"""

from __future__ import annotations

import heapq
import math
from collections.abc import Sequence

from ei_framework.world.stations import Station


class StationAgenda:
    """A lazy-deletion heap of (next event time, s; station position) over a fixed list of stations."""

    def __init__(self, stations: Sequence[Station]) -> None:
        self._stations = list(stations)
        self._position = {station: k for k, station in enumerate(self._stations)}
        self._heap: list[tuple[float, int]] = []
        for station in self._stations:
            self.touched(station)

    def touched(self, station: Station) -> None:
        """Record the station's clock after a request or an advance changed it."""
        at = station.next_event_time()
        if at < math.inf:
            heapq.heappush(self._heap, (at, self._position[station]))

    def next_time(self) -> float:
        """The earliest next event time over all stations, s; inf if every station waits for requests."""
        heap = self._heap
        while heap and not self._current(heap[0]):
            heapq.heappop(heap)
        return heap[0][0] if heap else math.inf

    def due(self, reached: float) -> list[Station]:
        """Stations whose next event is at or before ``reached``, in list order (which fixes the draw order).

        They leave the agenda; :meth:`touched` puts each back once it has been advanced.
        """
        heap = self._heap
        positions: set[int] = set()
        while heap and heap[0][0] <= reached:
            entry = heapq.heappop(heap)
            if self._current(entry):
                positions.add(entry[1])
        return [self._stations[k] for k in sorted(positions)]

    def _current(self, entry: tuple[float, int]) -> bool:
        """Whether a heap entry still is its station's next event time (later changes obsolete it)."""
        at, k = entry
        return self._stations[k].next_event_time() == at
