"""The fixed legs of the greedy estimates: storage spots and station centres, their positions and times.

Waypoints do not move, so a bucket's leg to each station centre is the same at every request for work; only
the legs from a robot's centre or its current waypoint change. Reading them from a table built once, and
the positions of many spots from one array, replaces the per-bucket and per-request Python loops that made
the greedy world's searches slow (``docs/performance.md``, session 8). Every entry is the value the
estimate computed before: the same ``hypot`` of the same difference over the same speed, so no score and
no decision changes.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Protocol

import numpy as np
import numpy.typing as npt

from ei_framework.api import AllocatorView, WaypointView

FloatArray = npt.NDArray[np.float64]
IndexArray = npt.NDArray[np.intp]


class GreedyView(AllocatorView, WaypointView, Protocol):
    """What the allocator reads: the warehouse and its waypoint graph, one object (typing only)."""


def distances(a: FloatArray, b: FloatArray) -> FloatArray:
    """Straight-line distances between the rows of ``a`` (n, 2) and ``b`` (m, 2), shape (n, m)."""
    delta = a[:, None, :] - b[None, :, :]
    return np.hypot(delta[..., 0], delta[..., 1])


class StaticLegs:
    """Spot and station-centre positions and the spot-to-centre times (s) at the top speed.

    Attributes:
        spot_xy: Position of each storage spot's waypoint, (n_spots, 2) map units.
        word_centres, letter_centres: Each word (letter) station's centre waypoint.
        word_centre_xy, letter_centre_xy: Position of each word (letter) station's centre waypoint, (n, 2).
        spot_to_word_s, spot_to_letter_s: Straight line from each spot's waypoint to each word (letter)
            station's centre over the top speed, (n_spots, n_stations) s.
    """

    def __init__(self, view: GreedyView) -> None:
        speed = view.config.max_velocity
        spot_waypoints = [view.spot_waypoint(s) for s in range(view.storage.n_spots)]
        # A bucket is found by its waypoint (the view's bucket_waypoints); this maps it back to its spot.
        self._spot_at = np.full(max(spot_waypoints, default=-1) + 1, -1, dtype=np.intp)
        self._spot_at[spot_waypoints] = np.arange(len(spot_waypoints))
        self.spot_xy = self._positions(view, spot_waypoints)
        self.word_centres = [view.word_station_waypoint(s) for s in range(len(view.word_stations))]
        self.letter_centres = [view.letter_station_waypoint(s) for s in range(len(view.letter_stations))]
        self.word_centre_xy = self._positions(view, self.word_centres)
        self.letter_centre_xy = self._positions(view, self.letter_centres)
        self.spot_to_word_s = distances(self.spot_xy, self.word_centre_xy) / speed
        self.spot_to_letter_s = distances(self.spot_xy, self.letter_centre_xy) / speed

    def bucket_spots(self, view: GreedyView, buckets: Sequence[int]) -> IndexArray:
        """The spot each stored bucket stands on, in the order given (ValueError for a carried one)."""
        spots: IndexArray = self._spot_at[view.bucket_waypoints(buckets)]
        return spots

    @staticmethod
    def _positions(view: GreedyView, waypoints: Sequence[int]) -> FloatArray:
        xy = np.array([view.waypoint_position(w) for w in waypoints], dtype=np.float64).reshape(-1, 2)
        xy.flags.writeable = False
        return xy
