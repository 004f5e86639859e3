"""A greedy allocator after the reference's greedytaskallocation (alphabet-soup reference, section 10).

Each idle robot takes the job with the least estimated time, where the estimate is deliberately crude so
that a call stays O(buckets x letters): straight-line distances over the top speed, plus the fixed handling
times, plus a station-queue term. The queue term counts the requests waiting at or being served by the
station and the robots this allocator has already sent there and that have not yet parked, times the
station's service time per request. Congestion on the way is ignored, as in the reference.

Rule for letter-station (refill) trips: a robot refills a bucket when no delivery is possible, or when the
best refill trip is estimated at no more than ``replenish_threshold_s``. Without refills the requests for
letters missing from stock are never served, the word stations stay full of unfinished words and deliveries
dry up; the threshold lets robots that happen to be close to a letter station refill before that happens,
without sending robots across the map while deliveries are still to be had.

A robot carrying a bucket delivers with it directly if the bucket holds a letter an open request needs
(saving a setdown and a pickup); otherwise it refills it if that pays by the rule above; otherwise it stores
it at the nearest free storage spot.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ei_framework.api import AllocatorView, Roam, Task, TaskAllocator, register_allocator

FloatArray = npt.NDArray[np.float64]

NO_STATION = -1


@register_allocator("greedy")
class GreedyAllocator(TaskAllocator):
    """Least-estimated-time delivery; refills when they pay; nearest free spot for storing."""

    @dataclass(frozen=True)
    class Params:
        """Parameters of the greedy allocator.

        Attributes:
            replenish_threshold_s: A refill trip whose estimated time (s) is at most this is taken even
                when a delivery is possible; refills happen anyway when no delivery is. 0 refills only
                when nothing can be delivered; infinity always prefers a refill when one is offered.
            use_carried_bucket: Let a robot take the bucket it carries on its next station trip instead
                of storing it first; off, every station trip starts from storage as in the reference.
            roam_distance: With nothing to do a robot moves to a random point within this distance (map
                units, per axis) of where it is, to get out of the way without crossing the map.
        """

        replenish_threshold_s: float = 6.0
        use_carried_bucket: bool = True
        roam_distance: float = 20.0

        def validate(self) -> None:
            """Reject values the estimates cannot use; messages start with the key, as build_params wants."""
            if math.isnan(self.replenish_threshold_s) or self.replenish_threshold_s < 0:
                raise ValueError(
                    f"replenish_threshold_s={self.replenish_threshold_s}: must be a time >= 0 s (inf allowed)"
                )
            if not (math.isfinite(self.roam_distance) and self.roam_distance >= 0):
                raise ValueError(f"roam_distance={self.roam_distance}: must be a finite distance >= 0")

    def __init__(self, params: Params, view: AllocatorView, rng: np.random.Generator) -> None:
        super().__init__(params, view, rng)
        n_robots = view.robot_count
        # The station each robot's current trip goes to, NO_STATION if none: a robot asks for a task only
        # when its previous one is done, so these are exactly the trips in progress.
        self._to_word_station = np.full(n_robots, NO_STATION, dtype=np.int64)
        self._to_letter_station = np.full(n_robots, NO_STATION, dtype=np.int64)

    def next_task(self, robot: int) -> Task:
        """Carrying: deliver with the bucket, refill it, or store it. Empty: deliver, refill or roam."""
        self._to_word_station[robot] = NO_STATION
        self._to_letter_station[robot] = NO_STATION
        if self.view.carried_bucket(robot) >= 0:
            return self._task_with_carried(robot)
        return self._task_from_storage(robot)

    # ---- the two situations
    def _task_with_carried(self, robot: int) -> Task:
        view = self.view
        bucket = view.carried_bucket(robot)
        here = view.robot_positions[robot]
        if self.params.use_carried_bucket:
            carried = np.array([bucket])
            request, _ = self._best_delivery(here, carried, from_storage=False)
            if request >= 0:
                task = view.claim_carried_delivery(robot, request)
                if task is not None:
                    self._to_word_station[robot] = task.request.station
                    return task
            bundle, _, eta = self._best_refill(here, carried, from_storage=False)
            if bundle >= 0 and eta <= self.params.replenish_threshold_s:
                refill = view.claim_carried_bundle(robot, bundle)
                if refill is not None:
                    self._to_letter_station[robot] = refill.bundle.station
                    return refill
        spot = self._nearest_free_spot(here)
        return view.claim_spot(robot, spot) if spot >= 0 else self._roam(here)

    def _task_from_storage(self, robot: int) -> Task:
        view = self.view
        here = view.robot_positions[robot]
        idle = np.flatnonzero(~view.bucket_busy)
        request, bucket_of_request = self._best_delivery(here, idle, from_storage=True)
        bundle, bucket_of_bundle, eta = self._best_refill(here, idle, from_storage=True)
        if bundle >= 0 and (request < 0 or eta <= self.params.replenish_threshold_s):
            refill = view.claim_bundle(bucket_of_bundle, bundle)
            self._to_letter_station[robot] = refill.bundle.station
            return refill
        if request >= 0:
            delivery = view.claim_delivery(bucket_of_request, request)
            self._to_word_station[robot] = delivery.request.station
            return delivery
        return self._roam(here)

    # ---- estimates
    def _best_delivery(
        self, here: FloatArray, buckets: npt.NDArray[np.int64], from_storage: bool
    ) -> tuple[int, int]:
        """(open-request index, bucket) of the quickest delivery, (-1, -1) if none is possible.

        For a carried bucket (``from_storage`` False) the pickup leg and its handling time are zero.
        """
        view = self.view
        requests = view.word_manager.open_requests
        if not requests or buckets.size == 0:
            return -1, -1
        letters = np.fromiter((r.letter for r in requests), dtype=np.int64, count=len(requests))
        stations = np.fromiter((r.station for r in requests), dtype=np.int64, count=len(requests))
        holds = view.inventory.counts[np.ix_(buckets, letters)] > 0
        if not holds.any():
            return -1, -1
        config = view.config
        queue_s = self._word_queue_lengths()[stations] * config.bucket_to_letter_time
        eta = self._trip_times(here, buckets, view.word_station_xy[stations], from_storage) + queue_s
        eta = np.where(holds, eta, np.inf)
        row, col = np.unravel_index(int(np.argmin(eta)), eta.shape)
        return int(col), int(buckets[row])

    def _best_refill(
        self, here: FloatArray, buckets: npt.NDArray[np.int64], from_storage: bool
    ) -> tuple[int, int, float]:
        """(offered-bundle index, bucket, estimated time s) of the quickest refill, (-1, -1, inf) if none."""
        view = self.view
        config = view.config
        bundles = view.letter_manager.available
        if not bundles or buckets.size == 0:
            return -1, -1, math.inf
        counts = view.inventory.counts
        room = view.inventory.capacity - counts[buckets].sum(axis=1)
        fits = room >= config.bundle_size
        if not fits.any():
            return -1, -1, math.inf
        stations = np.fromiter((b.station for b in bundles), dtype=np.int64, count=len(bundles))
        queue_s = self._letter_queue_lengths()[stations] * config.letter_to_bucket_time
        eta = self._trip_times(here, buckets, view.letter_station_xy[stations], from_storage)
        eta = eta + queue_s + config.letter_to_bucket_time
        eta[~fits] = np.inf
        row, col = np.unravel_index(int(np.argmin(eta)), eta.shape)
        return int(col), int(buckets[row]), float(eta[row, col])

    def _trip_times(
        self, here: FloatArray, buckets: npt.NDArray[np.int64], targets: FloatArray, from_storage: bool
    ) -> FloatArray:
        """Seconds to fetch each bucket (if stored) and drive it to each target, shape (buckets, targets).

        The service at the target is added by the caller; for word stations it is the same for every
        option and does not change the choice.
        """
        view = self.view
        config = view.config
        bucket_xy = view.bucket_positions[buckets]
        to_target = np.hypot(*(bucket_xy[:, None, :] - targets[None, :, :]).transpose(2, 0, 1))
        if not from_storage:
            return to_target / config.max_velocity
        to_bucket = np.hypot(*(bucket_xy - here).T)
        return (to_bucket[:, None] + to_target) / config.max_velocity + config.bucket_pickup_setdown_time

    def _word_queue_lengths(self) -> FloatArray:
        """Per word station: requests waiting or in service plus robots still on their way there."""
        view = self.view
        stations = view.word_stations
        queued = np.array([s.pending_requests + s.busy for s in stations], dtype=np.float64)
        return queued + self._on_the_way(self._to_word_station, view.word_station_xy)

    def _letter_queue_lengths(self) -> FloatArray:
        """Per letter station: as :meth:`_word_queue_lengths`."""
        view = self.view
        stations = view.letter_stations
        queued = np.array([s.pending_requests + s.busy for s in stations], dtype=np.float64)
        return queued + self._on_the_way(self._to_letter_station, view.letter_station_xy)

    def _on_the_way(self, targets: npt.NDArray[np.int64], station_xy: FloatArray) -> FloatArray:
        """Robots with a trip to each station that are not yet parked at it (parked ones have filed).

        A robot within a station radius of the centre has arrived and its request is in the station's
        queue already; counting it again would double its weight.
        """
        travelling = np.flatnonzero(targets != NO_STATION)
        if travelling.size == 0:
            return np.zeros(len(station_xy))
        where = station_xy[targets[travelling]]
        away = np.hypot(*(self.view.robot_positions[travelling] - where).T) > self.view.config.station_radius
        return np.bincount(targets[travelling][away], minlength=len(station_xy)).astype(np.float64)

    # ---- storing and roaming
    def _nearest_free_spot(self, here: FloatArray) -> int:
        """The free storage spot closest to ``here``, -1 if none is free."""
        storage = self.view.storage
        free = storage.free_spots()
        if not free:
            return -1
        xy = np.array([storage.position(spot) for spot in free])
        return int(free[int(np.argmin(np.hypot(*(xy - here).T)))])

    def _roam(self, here: FloatArray) -> Roam:
        """A point uniform over where a robot centre can be, within ``roam_distance`` per axis of ``here``."""
        return self.view.roam(self.rng, near=here, within=self.params.roam_distance)
