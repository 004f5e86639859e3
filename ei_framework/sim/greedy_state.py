"""The greedy world as its allocator sees it: the warehouse views plus its waypoint graph.

It is the simple world's :class:`~ei_framework.sim.warehouse_state.WarehouseState` (robots, stock, orders,
stations, idle buckets, the give-backs) with the greedy world's storage books
(:class:`~ei_framework.world.greedy_storage.GreedyStorage`, ``docs/greedy-world.md`` sections 8.1, 8.5 and
8.7) and the :class:`~ei_framework.api.view.WaypointView`: waypoint positions and the spot, bucket and
station-centre waypoints come from the layout, current waypoints and robots per waypoint from the kernel.

The claims differ where the books do: a carried bucket holds no spot (the reference frees it at the pickup),
so a trip with it reserves none; a store reserves its spot at once for the carried bucket.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import numpy.typing as npt

from ei_framework import _kernel
from ei_framework.api.tasks import DeliverLetter, FetchBundle, StoreBucket
from ei_framework.sim.warehouse_state import WarehouseState
from ei_framework.world.greedy_storage import GreedyStorage
from ei_framework.world.warehouse import Warehouse
from ei_framework.world.waypoint_layout import WaypointLayout

FloatArray = npt.NDArray[np.float64]


class GreedyState(WarehouseState):
    """A greedy-world warehouse, its fleet (with the waypoint graph installed) and each robot's task."""

    def __init__(self, warehouse: Warehouse, fleet: _kernel.Fleet, graph: _kernel.WaypointGraph) -> None:
        if warehouse.waypoints is None or not isinstance(warehouse.storage, GreedyStorage):
            raise ValueError("GreedyState needs a greedy-world warehouse (build_greedy_warehouse)")
        super().__init__(warehouse, fleet)
        self.layout: WaypointLayout = warehouse.waypoints
        self.graph = graph
        self._books: GreedyStorage = warehouse.storage
        # Views into kernel memory, fetched once (each property access makes a new numpy object).
        self._current = fleet.current_waypoints
        self._counts = graph.robot_counts
        self._spot_waypoints = self.layout.spots
        self._word_centres = self.layout.word_queues[:, 1]
        self._letter_centres = self.layout.letter_queues[:, 1]

    @property
    def storage(self) -> GreedyStorage:  # type: ignore[override]  # the greedy world's books
        """Storage spots in spot order (the layout's spot waypoints) and which are free."""
        return self._books

    # ---- WaypointView
    def current_waypoint(self, robot: int) -> int | None:
        """The waypoint the robot drives to or stands at; None in a free move and before its first route."""
        waypoint = int(self._current[robot])
        return None if waypoint < 0 else waypoint

    def robots_at_waypoint(self, waypoint: int) -> int:
        """Robots whose current waypoint is ``waypoint``."""
        return int(self._counts[waypoint])

    def waypoint_position(self, waypoint: int) -> FloatArray:
        """Position of a waypoint, map units, shape (2,)."""
        position: FloatArray = self.layout.positions[waypoint]
        return position

    def spot_waypoint(self, spot: int) -> int:
        """The waypoint of a storage spot."""
        return int(self._spot_waypoints[spot])

    def bucket_waypoint(self, bucket: int) -> int:
        """The spot waypoint a bucket stands on; ValueError while it is carried."""
        spot = self._books.stored_spot(bucket)
        if spot is None:
            raise ValueError(f"bucket {bucket} is not in storage (it is carried)")
        return int(self._spot_waypoints[spot])

    def bucket_waypoints(self, buckets: Sequence[int]) -> npt.NDArray[np.int64]:
        """The spot waypoint each bucket stands on, in the order given; ValueError if one is carried."""
        waypoints: npt.NDArray[np.int64] = self._spot_waypoints[self._books.stored_spots(buckets)]
        return waypoints

    def word_station_waypoint(self, station: int) -> int:
        """The centre waypoint of a word station."""
        return int(self._word_centres[station])

    def letter_station_waypoint(self, station: int) -> int:
        """The centre waypoint of a letter station."""
        return int(self._letter_centres[station])

    # ---- claims with the greedy books
    def claim_carried_delivery(self, robot: int, request_index: int) -> DeliverLetter:
        """An open request for a word-station trip with the carried bucket, which reserves no spot."""
        bucket = self._carried_for_trip(robot)
        return DeliverLetter(bucket, self.warehouse.word_manager.take_open_request(request_index))

    def claim_carried_bundle(self, robot: int, bundle_index: int) -> FetchBundle:
        """An offered bundle for a letter-station trip with the carried bucket, which reserves no spot."""
        bucket = self._carried_for_trip(robot)
        return FetchBundle(bucket, self.warehouse.letter_manager.take_available(bundle_index))

    def claim_spot(self, robot: int, spot: int) -> StoreBucket:
        """Reserve a free spot for the carried bucket now (section 8.5); ValueError if it is not free."""
        bucket = self.carried_bucket(robot)
        if bucket < 0:
            raise ValueError(f"robot {robot} carries no bucket to store")
        self._books.reserve(bucket, spot)
        return StoreBucket(bucket, spot)

    def claim_oldest_spot(self, robot: int) -> StoreBucket | None:
        """The greedy world keeps no age of its free spots: its allocator names one (:meth:`claim_spot`)."""
        raise ValueError(
            "the greedy world's storage has no oldest free spot; name one with claim_spot (closest_free)"
        )

    def release_spot(self, bucket: int) -> int:
        """Free the spot a bucket holds, standing on it or sent to it (the pickup, an aborted store)."""
        return self._books.release(bucket)

    def abandon(self, task: DeliverLetter | FetchBundle) -> None:
        """Not in this world: its allocator gives back an aborted task's claims (``task_aborted``)."""
        raise RuntimeError("the greedy world's allocator keeps its own books at an abort (task_aborted)")

    def _carried_for_trip(self, robot: int) -> int:
        bucket = self.carried_bucket(robot)
        if bucket < 0:
            raise ValueError(f"robot {robot} carries no bucket")
        if self._books.spot_of(bucket) is not None:
            raise ValueError(f"carried bucket {bucket} still holds spot {self._books.spot_of(bucket)}")
        self.bucket_busy[bucket] = True
        return bucket
