"""The greedy world's storage books: which spots are free and which spot each bucket holds.

The greedy reference (``docs/greedy-world.md`` sections 8.1, 8.5 and 8.7) differs from the simple world's
:class:`~ei_framework.world.layout.StorageSpots` in three ways: a bucket's spot is freed the moment the
bucket is picked up (not when its station task ends), a returning bucket goes to the free spot closest to
the robot (not the oldest), and the spot is taken when the robot is sent to store, for the bucket it
carries. Spots are numbered 0 .. n_spots - 1 in waypoint order (:attr:`WaypointLayout.spots`).

The reference keeps its free spots in a hash set, so ties of the closest spot go to an order fixed within a
JVM run that cannot be reproduced; here the free spots are listed, and ties broken, in spot order.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import numpy.typing as npt

from ei_framework.world.waypoint_layout import WaypointLayout, nearest

FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.int64]

NONE = -1


class GreedyStorage:
    """Free spots and each bucket's spot, with the reference's rules checked as invariants.

    A bucket holds a spot while it stands on it and from the moment a robot is sent to store it there; it
    holds none while carried otherwise. So at most ``n_buckets`` spots are taken and at least
    ``n_spots - n_buckets`` are always free (section 8.5: a free spot always exists).
    """

    def __init__(self, positions: npt.ArrayLike, bucket_spots: Sequence[int]) -> None:
        """Spot centres (map units, shape (n_spots, 2), in spot order) and each bucket's starting spot.

        Raises:
            ValueError: Two buckets start on one spot, or a spot index is out of range.
        """
        self._positions = np.array(positions, dtype=np.float64).reshape(-1, 2)
        self._positions.flags.writeable = False
        n_spots = len(self._positions)
        spots = np.asarray(bucket_spots, dtype=np.int64)
        if spots.size and (spots.min() < 0 or spots.max() >= n_spots):
            raise ValueError(f"bucket_spots={spots.tolist()} is invalid: spots are 0 .. {n_spots - 1}")
        if len(np.unique(spots)) != len(spots):
            raise ValueError(f"bucket_spots={spots.tolist()} is invalid: two buckets start on one spot")
        self._spot_of = spots.copy()
        self._on_spot = np.ones(len(spots), dtype=bool)  # standing on its spot, not on the way to it
        self._holder = np.full(n_spots, NONE, dtype=np.int64)
        self._holder[spots] = np.arange(len(spots))

    @classmethod
    def from_layout(cls, layout: WaypointLayout, bucket_waypoints: npt.ArrayLike) -> GreedyStorage:
        """The storage of a waypoint layout, with bucket k on the spot waypoint ``bucket_waypoints[k]``.

        Raises:
            ValueError: A bucket waypoint is not a storage spot, or two buckets share one.
        """
        spot_waypoints = layout.spots
        index = np.full(layout.n_waypoints, NONE, dtype=np.int64)
        index[spot_waypoints] = np.arange(len(spot_waypoints))
        waypoints = np.asarray(bucket_waypoints, dtype=np.int64)
        spots = index[waypoints]
        if (spots == NONE).any():
            bad = int(waypoints[np.flatnonzero(spots == NONE)[0]])
            raise ValueError(f"bucket_waypoints: waypoint {bad} is not a storage spot")
        return cls(layout.positions[spot_waypoints], spots.tolist())

    # ---- reading
    @property
    def n_spots(self) -> int:
        """Storage spots in all, free or taken."""
        return len(self._positions)

    @property
    def n_buckets(self) -> int:
        """Buckets the books know."""
        return len(self._spot_of)

    def position(self, spot: int) -> FloatArray:
        """Centre of a spot, map units, shape (2,)."""
        centre: FloatArray = self._positions[spot]
        return centre

    def free_spots(self) -> list[int]:
        """Free spots in spot order (the order that breaks ties of :meth:`closest_free`)."""
        return np.flatnonzero(self._holder == NONE).tolist()

    def spot_of(self, bucket: int) -> int | None:
        """The spot a bucket holds (standing on it, or sent to it), None if it holds none."""
        spot = int(self._spot_of[bucket])
        return None if spot == NONE else spot

    def stored_spot(self, bucket: int) -> int | None:
        """The spot a bucket stands on, None while it is carried."""
        return self.spot_of(bucket) if self._on_spot[bucket] else None

    def stored_spots(self, buckets: Sequence[int]) -> IntArray:
        """The spot each bucket stands on, in the order given.

        Raises:
            ValueError: A bucket is carried (it stands on no spot).
        """
        index = np.asarray(buckets, dtype=np.intp)
        carried = ~self._on_spot[index] | (self._spot_of[index] == NONE)
        if carried.any():
            raise ValueError(
                f"bucket {int(index[np.flatnonzero(carried)[0]])} is not in storage (it is carried)"
            )
        spots: IntArray = self._spot_of[index]
        return spots

    def closest_free(self, point: npt.ArrayLike) -> int | None:
        """The free spot nearest to ``point`` in a straight line, the first in spot order on a tie.

        None only when no spot is free, which the books never allow with fewer buckets than spots.
        """
        free = np.flatnonzero(self._holder == NONE)
        if not free.size:
            return None
        return int(free[nearest(self._positions[free], point)])

    # ---- changing
    def reserve(self, bucket: int, spot: int) -> None:
        """Take a free spot for a carried bucket that a robot is sent to store there (section 8.5).

        Raises:
            ValueError: The spot is not free, or the bucket already holds a spot. The reference frees a
                wrong entry and keeps the old spot in that case (section 8.7); here it is refused.
        """
        if self._holder[spot] != NONE:
            raise ValueError(f"storage spot {spot} is not free (bucket {self._holder[spot]} holds it)")
        if self._spot_of[bucket] != NONE:
            raise ValueError(f"bucket {bucket} already holds storage spot {self._spot_of[bucket]}")
        self._holder[spot] = bucket
        self._spot_of[bucket] = spot
        self._on_spot[bucket] = False

    def set_down(self, bucket: int, spot: int) -> None:
        """A bucket was set down at ``spot``, the spot reserved for it.

        Raises:
            ValueError: The bucket does not hold that spot (only store tasks set buckets down, at their
                reserved spot) or already stands on it.
        """
        if self._spot_of[bucket] != spot or self._on_spot[bucket]:
            raise ValueError(
                f"bucket {bucket} set down at spot {spot}, but it was sent to {self.spot_of(bucket)}"
                + (" and stands on it already" if self._on_spot[bucket] else "")
            )
        self._on_spot[bucket] = True

    def release(self, bucket: int) -> int:
        """Free the spot a bucket holds; returns the spot.

        The greedy reference frees a spot the moment its bucket is picked up (section 8.7), so a robot
        carrying a bucket holds no spot until it is sent to store it; the same call frees the spot of a
        store that was aborted before the bucket reached it.

        Raises:
            ValueError: The bucket holds no spot (the reference would add an empty entry to its free set).
        """
        spot = int(self._spot_of[bucket])
        if spot == NONE:
            raise ValueError(f"bucket {bucket} holds no storage spot to free")
        self._holder[spot] = NONE
        self._spot_of[bucket] = NONE
        self._on_spot[bucket] = False
        return spot

    def check(self) -> None:
        """The books agree with themselves: each taken spot's holder holds it, and enough spots are free.

        Raises:
            AssertionError: Which invariant broke.
        """
        taken = np.flatnonzero(self._holder != NONE)
        holders = self._holder[taken]
        assert (self._spot_of[holders] == taken).all(), "a taken spot's bucket holds another spot"
        assert np.count_nonzero(self._spot_of != NONE) == len(taken), "a bucket holds a spot not taken"
        assert not (self._on_spot & (self._spot_of == NONE)).any(), "a bucket stands on no spot"
        free = self.n_spots - len(taken)
        assert free >= self.n_spots - self.n_buckets, "fewer free spots than spots minus buckets"
