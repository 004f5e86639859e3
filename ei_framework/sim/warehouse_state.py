"""The warehouse as task allocators and state features see it (the public views' implementation).

It implements :class:`~ei_framework.api.view.AllocatorView`: stock, orders, stations, storage, bucket
availability, robot positions and tasks. Allocators read it freely and claim work only through the
``claim_*`` methods, which keep the books (open requests, offered bundles, storage spots, busy buckets)
consistent so that no two robots are ever sent for the same bucket, request or bundle.
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt

from ei_framework import _kernel
from ei_framework.api.tasks import DeliverLetter, FetchBundle, Roam, StoreBucket, Task
from ei_framework.world.inventory import Inventory
from ei_framework.world.layout import StorageSpots
from ei_framework.world.orders import AvailableBundle, LetterManager, OpenRequest, WordOrderManager
from ei_framework.world.stations import LetterStation, WordStation
from ei_framework.world.warehouse import Warehouse


class WarehouseState:
    """A warehouse, the fleet that serves it and each robot's current task."""

    def __init__(self, warehouse: Warehouse, fleet: _kernel.Fleet) -> None:
        self.warehouse = warehouse
        self.fleet = fleet
        self.config = warehouse.config
        # Each robot's current task: written by the task executor, read by the views' ``task_of``.
        self.tasks: list[Task | None] = [None] * fleet.robot_count
        # A bucket is busy from the moment a task claims it until it is set down in storage again.
        self.bucket_busy = np.zeros(warehouse.config.n_buckets, dtype=bool)
        # When each bucket last became idle, as a rank: the reference keeps its idle buckets in a set that
        # iterates in insertion order, starts in bucket-array order, and a stored bucket rejoins at the back.
        self._idle_since = np.arange(warehouse.config.n_buckets, dtype=np.int64)
        self._releases = warehouse.config.n_buckets
        self.word_station_xy = np.array([s.xy for s in warehouse.word_stations])
        self.letter_station_xy = np.array([s.xy for s in warehouse.letter_stations])
        # Views into kernel memory, valid for the fleet's life; fetched once, as the fleet's properties make a
        # new numpy object at every access, and these are read several times per task.
        self._carrying = fleet.carrying
        self._positions = fleet.positions

    # ---- reading: robots
    @property
    def robot_count(self) -> int:
        """Robots in the fleet."""
        return self.fleet.robot_count

    @property
    def robot_positions(self) -> npt.NDArray[np.float64]:
        """Robot centres now, (N, 2) map units (a read-only view into the kernel)."""
        return self._positions

    @property
    def robot_headings(self) -> npt.NDArray[np.float64]:
        """Robot headings now, (N,) radians (a read-only view into the kernel)."""
        return self.fleet.headings

    def carried_bucket(self, robot: int) -> int:
        """The bucket a robot carries, -1 if none."""
        return int(self._carrying[robot])

    def task_of(self, robot: int) -> Task | None:
        """The robot's current task, None before its first and between two tasks."""
        return self.tasks[robot]

    # ---- reading: the world's parts, as the views type them
    @property
    def inventory(self) -> Inventory:
        """What every bucket holds."""
        return self.warehouse.inventory

    @property
    def word_manager(self) -> WordOrderManager:
        """Open letter requests of the word stations."""
        return self.warehouse.word_manager

    @property
    def letter_manager(self) -> LetterManager:
        """Bundles offered by the letter stations."""
        return self.warehouse.letter_manager

    @property
    def word_stations(self) -> list[WordStation]:
        """Word stations, by index."""
        return self.warehouse.word_stations

    @property
    def letter_stations(self) -> list[LetterStation]:
        """Letter stations, by index."""
        return self.warehouse.letter_stations

    @property
    def storage(self) -> StorageSpots:
        """Storage spots and their free FIFO (the greedy world's state overrides this with its own books)."""
        storage = self.warehouse.storage
        if not isinstance(storage, StorageSpots):
            raise TypeError("the simple world's state was given the greedy world's storage: use GreedyState")
        return storage

    # ---- reading: buckets
    @property
    def bucket_positions(self) -> npt.NDArray[np.float64]:
        """Bucket centres now, (M, 2) map units."""
        return self.fleet.bucket_positions

    def idle_stored_buckets(self) -> list[int]:
        """Buckets resting in storage that no task has claimed, in bucket-array order."""
        # tolist() makes the Python ints in C: this runs once per task assignment, over thousands of buckets
        # on a large map.
        return (~self.bucket_busy).nonzero()[0].tolist()

    def idle_stored_buckets_by_release(self) -> list[int]:
        """The same buckets in the order they last became idle, longest idle first.

        This is the reference's order for choosing a bucket to refill (its idle-bucket set), not the
        array order its delivery scan uses.
        """
        if np.count_nonzero(self.bucket_busy) == self.bucket_busy.size:  # a quarter of ndarray.all()'s time
            return []  # the common case of a crowded run, asked at every idle robot's evaluation
        idle = (~self.bucket_busy).nonzero()[0]
        return idle[np.argsort(self._idle_since[idle])].tolist()

    # ---- claiming
    def claim_delivery(self, bucket: int, request_index: int) -> DeliverLetter:
        """Claim an idle stored bucket and an open request for a word-station trip."""
        self._claim_bucket(bucket)
        request = self.warehouse.word_manager.take_open_request(request_index)
        return DeliverLetter(bucket, request)

    def claim_bundle(self, bucket: int, bundle_index: int) -> FetchBundle:
        """Claim an idle stored bucket and an offered bundle for a letter-station trip."""
        self._claim_bucket(bucket)
        bundle = self.warehouse.letter_manager.take_available(bundle_index)
        return FetchBundle(bucket, bundle)

    def claim_carried_delivery(self, robot: int, request_index: int) -> DeliverLetter | None:
        """Claim an open request for a trip with the bucket the robot already carries.

        The carried bucket is busy already (it stays so until it is stored again). Its spot was released
        when its previous station task ended, and the executor releases the bucket's spot again when
        this one ends; so the bucket first takes the oldest free spot as its home for the trip, exactly
        as a bucket leaving storage keeps its spot. None (and nothing claimed) if no spot is free.
        """
        bucket = self._hold_spot_for_carried(robot)
        if bucket is None:
            return None
        request = self.warehouse.word_manager.take_open_request(request_index)
        return DeliverLetter(bucket, request)

    def claim_carried_bundle(self, robot: int, bundle_index: int) -> FetchBundle | None:
        """Claim an offered bundle for a letter-station trip with the carried bucket (see above)."""
        bucket = self._hold_spot_for_carried(robot)
        if bucket is None:
            return None
        bundle = self.warehouse.letter_manager.take_available(bundle_index)
        return FetchBundle(bucket, bundle)

    def claim_oldest_spot(self, robot: int) -> StoreBucket | None:
        """Reserve the oldest free storage spot for the robot's bucket (the reference's rule)."""
        bucket = self.carried_bucket(robot)
        if bucket < 0:
            raise ValueError(f"robot {robot} carries no bucket to store")
        spot = self.storage.reserve_oldest()
        return None if spot is None else StoreBucket(bucket, spot)

    def claim_spot(self, robot: int, spot: int) -> StoreBucket:
        """Reserve a specific free spot for the robot's bucket (allocators that choose by distance)."""
        bucket = self.carried_bucket(robot)
        if bucket < 0:
            raise ValueError(f"robot {robot} carries no bucket to store")
        if not self.storage.reserve(spot):
            raise ValueError(f"storage spot {spot} is not free")
        return StoreBucket(bucket, spot)

    def abandon(self, task: DeliverLetter | FetchBundle) -> None:
        """Undo the claims of a station task whose pickup failed (the reference aborts it).

        Its request or bundle is offered again first in its list; its bucket stays at its spot and joins the
        back of the idle order, as a bucket set down does.
        """
        if isinstance(task, DeliverLetter):
            self.warehouse.word_manager.return_open_request(task.request)
        else:
            self.warehouse.letter_manager.return_available(task.bundle)
        self.release_bucket(task.bucket)

    def release_bucket(self, bucket: int) -> None:
        """A bucket is back in storage and free for any task; it goes to the back of the idle order."""
        self.bucket_busy[bucket] = False
        self._idle_since[bucket] = self._releases
        self._releases += 1

    def requeue_request(self, request_index: int) -> OpenRequest:
        """Move an open request to the end of the list, unclaimed (the greedy reference's give-back)."""
        return self.warehouse.word_manager.requeue_open_request(request_index)

    def give_back_request(self, request: OpenRequest) -> None:
        """Offer a claimed request again, at the end of the list."""
        self.warehouse.word_manager.append_open_request(request)

    def give_back_bundle(self, bundle: AvailableBundle) -> None:
        """Offer a claimed bundle again, at the end of the list."""
        self.warehouse.letter_manager.append_available(bundle)

    def release_spot(self, bucket: int) -> int:
        """Free the storage spot a bucket holds (the executor's release at the end of a station task)."""
        return self.warehouse.storage.release(bucket)

    def roam(
        self,
        rng: np.random.Generator,
        near: npt.ArrayLike | None = None,
        within: float = math.inf,
    ) -> Roam:
        """A point to get out of the way: uniform over where a robot centre can be, [r, W - r] x [r, H - r].

        The reference draws its roam points over exactly that rectangle (r = robot radius), so every goal
        is one a robot can arrive at. ``near`` and ``within`` (map units, per axis) narrow the draw to the
        part of the rectangle within that distance of a point, for allocators that make small moves; the
        draw stays uniform there rather than clipping, which would pile goals onto the wall line.
        x is drawn before y, as in the reference.
        """
        r = self.config.robot_radius
        if near is None:
            # The common case without arrays: a roam is drawn at nearly every task of a crowded run.
            return Roam(
                float(rng.uniform(r, self.config.map_width - r)),
                float(rng.uniform(r, self.config.map_height - r)),
            )
        centre = np.asarray(near, dtype=np.float64)
        low = np.maximum(np.array([r, r]), centre - within)
        high = np.minimum(np.array([self.config.map_width - r, self.config.map_height - r]), centre + within)
        x = float(rng.uniform(low[0], high[0]))
        y = float(rng.uniform(low[1], high[1]))
        return Roam(x, y)

    def _hold_spot_for_carried(self, robot: int) -> int | None:
        bucket = self.carried_bucket(robot)
        if bucket < 0:
            raise ValueError(f"robot {robot} carries no bucket")
        storage = self.storage
        if storage.spot_of(bucket) is not None:
            raise ValueError(f"carried bucket {bucket} still holds spot {storage.spot_of(bucket)}")
        spot = storage.reserve_oldest()
        if spot is None:
            return None
        storage.store(bucket, spot)
        self.bucket_busy[bucket] = True
        return bucket

    def _claim_bucket(self, bucket: int) -> None:
        if self.bucket_busy[bucket]:
            raise ValueError(f"bucket {bucket} is already claimed by another task")
        self.bucket_busy[bucket] = True
