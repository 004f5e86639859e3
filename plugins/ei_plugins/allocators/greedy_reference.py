"""The greedy world's own allocation, rule for rule (``docs/greedy-world.md`` sections 8.2-8.7).

Each robot's agent has a mode. In deliver mode it tries a delivery first and a letter-station trip
second, in pickup mode the other way round; a success of the second kind switches the mode (deciding to
store the carried bucket first counts as a success), and with neither it gets out of the way. Every choice
is the least of crude time estimates: straight lines between waypoints over the top speed, fixed handling
times, and a station queue term that grows with the square of the robots heading to the station's centre.
Ties go to the first candidate in the reference's orders (the carried bucket, then the idle buckets longest
idle first; requests and bundles in list order), which is what ``np.argmin`` returns, since it keeps the
first of equal minima.

The agents keep the shared books themselves, through the view's claims and the event hooks: a spot is
freed at the pickup, a bucket set down is idle again, and an aborted task gives back what it claimed (or,
as in the reference, loses the request of a failed pickup: ``lose_request_on_failed_pickup``).

The reference computes in single precision; this computes in double, so near-ties may fall the other way.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ei_framework.api import (
    AllocatorView,
    ConfigError,
    DeliverLetter,
    FetchBundle,
    Roam,
    StoreBucket,
    Task,
    TaskAllocator,
    WaypointView,
    register_allocator,
)
from ei_plugins.allocators.greedy_legs import GreedyView, StaticLegs, distances

FloatArray = npt.NDArray[np.float64]

NONE = -1


@register_allocator("greedy_reference")
class GreedyReference(TaskAllocator):
    """The reference greedy world's allocator: time estimates, two modes, the closest free spot."""

    needs_waypoints = True

    @dataclass(frozen=True)
    class Params:
        """Constants of the reference's estimates and moves (the transfer and handling times are the world's).

        Attributes:
            queue_gap_robot_diameters: A station's queue estimate (s) is ((transfer time + this many robot
                diameters) / top speed) k^queue_power, k the robots whose current waypoint is the station's
                centre. The reference adds the time (s) and the length (map units) before dividing; its 5
                diameters stand for the room a robot takes in the queue.
            queue_power: The power of k above; 2 in the reference.
            random_move_robot_radii: With nothing to do an empty robot moves by a uniform offset of up to
                this many robot radii per axis.
            random_move_margin_robot_radii: ... and the point is then clamped this many robot radii from
                the map edges.
            lose_request_on_failed_pickup: Reference quirk (true): a task aborted while the robot carries
                no bucket (a failed pickup) gives back neither its request nor its bundle, so that letter
                is never requested again and that bundle never offered again. False gives them back, at the
                end of their lists.
        """

        queue_gap_robot_diameters: float = 5.0
        queue_power: float = 2.0
        random_move_robot_radii: float = 1.0
        random_move_margin_robot_radii: float = 8.0
        lose_request_on_failed_pickup: bool = True

        def validate(self) -> None:
            """Reject values the estimates cannot use; messages start with the key, as build_params wants."""
            for key in (
                "queue_gap_robot_diameters",
                "queue_power",
                "random_move_robot_radii",
                "random_move_margin_robot_radii",
            ):
                value = getattr(self, key)
                if not (math.isfinite(value) and value >= 0):
                    raise ValueError(f"{key}={value}: must be a finite number >= 0")

    def __init__(self, params: Params, view: AllocatorView, rng: np.random.Generator) -> None:
        if not isinstance(view, WaypointView):
            raise ConfigError(
                "allocator=greedy_reference needs world=greedy: it reads the waypoint graph (robots' current "
                "waypoints, robots per waypoint), which this world does not have"
            )
        super().__init__(params, view, rng)
        self.graph: GreedyView = view  # narrowed by the isinstance check above
        self._deliver_mode = np.ones(view.robot_count, dtype=bool)
        # The spot each robot was sent to store its bucket at, until it sets it down (section 8.7).
        self._reserved_spot = np.full(view.robot_count, NONE, dtype=np.int64)
        self._legs = StaticLegs(self.graph)
        # A small move's amplitude, its margin off the map edges, and the upper bounds of x and y (map units).
        config = view.config
        r = config.robot_radius
        margin = params.random_move_margin_robot_radii * r
        self._small_move = (
            2 * params.random_move_robot_radii * r,
            margin,
            config.map_width - margin,
            config.map_height - margin,
        )

    # ---- section 8.2: modes
    def next_task(self, robot: int) -> Task:
        """Try the mode's preferred kind of work, then the other kind (switching mode), else move away."""
        # Read once for both searches: a search that finds nothing claims no bucket.
        view = self.graph
        idle = view.idle_stored_buckets_by_release()
        if not idle and view.carried_bucket(robot) < 0:
            # Nothing to carry and nothing to fetch with: in either mode the letter trip fails at once and the
            # delivery search fails after rotating the head request, and the mode stays. This is nearly every
            # request of a crowded run (docs/performance.md, session 12), so the letter trip is not asked.
            if self._delivery(robot, idle) is not None:
                raise RuntimeError(f"robot {robot} was given a delivery with no bucket to carry or fetch")
            return self._move_a_little(robot)
        if self._deliver_mode[robot]:
            task = self._delivery(robot, idle)
            if task is None and (task := self._letter_trip(robot, idle)) is not None:
                self._deliver_mode[robot] = False
        else:
            task = self._letter_trip(robot, idle)
            if task is None and (task := self._delivery(robot, idle)) is not None:
                self._deliver_mode[robot] = True
        return task if task is not None else self._out_of_the_way(robot)

    def in_deliver_mode(self, robot: int) -> bool:
        """Whether the robot's agent prefers deliveries (its mode, section 8.2)."""
        return bool(self._deliver_mode[robot])

    # ---- section 8.3: delivery
    def _delivery(self, robot: int, idle: list[int]) -> Task | None:
        """A word-station trip, storing the carried bucket first, or None (the head request rotated).

        ``idle`` is the idle stored buckets, longest idle first (the view's idle_stored_buckets_by_release).
        """
        view = self.graph
        words = view.word_manager
        if not words.has_open_requests:
            return None
        carried = view.carried_bucket(robot)
        current = view.current_waypoint(robot) if carried >= 0 else None
        scores_carried = current is not None  # a carried bucket without a current waypoint is no candidate
        candidates = [*idle, carried] if scores_carried else idle
        if not candidates or not self._any_requested(candidates):
            # Every score is inf without a bucket holding a requested letter, whatever the legs and queues:
            # the outcome below (head rotated, stored at the closest spot if carrying) is known without
            # reading a request. This is the common case of a crowded run, where idle robots ask again at
            # every evaluation and every bucket is claimed.
            view.requeue_request(0)
            return None if carried < 0 else self._store(robot, self._closest_free_spot(robot))

        requests = words.open_requests
        letters = np.array([r.letter for r in requests], dtype=np.int64)
        holds = view.inventory.counts
        carried_matches = holds[carried, letters] > 0 if scores_carried else None
        idle_matches = holds[np.asarray(idle, dtype=np.intp)][:, letters] > 0 if idle else None

        legs = self._legs
        stations = np.array([r.station for r in requests], dtype=np.intp)
        # Scores depend on a request only through its station: each is worked out per station, then spread.
        queue = self._queues(legs.word_centres, view.config.bucket_to_letter_time)
        speed = view.config.max_velocity
        handling = view.config.bucket_pickup_setdown_time
        here = view.robot_positions[robot]

        best_time, best_bucket, best_request, best_spot = math.inf, NONE, NONE, NONE
        if carried_matches is not None and current is not None:
            to_centre = distances(self._xy(current)[None, :], legs.word_centre_xy)[0] / speed
            scores = np.where(carried_matches, np.maximum(to_centre, queue)[stations], math.inf)
            request = int(np.argmin(scores))
            if scores[request] < math.inf:
                best_time, best_bucket, best_request = float(scores[request]), carried, request

        if idle_matches is not None:
            spots = legs.bucket_spots(view, idle)
            per_station = np.maximum(legs.spot_to_word_s[spots], queue[None, :])
            scores = np.where(idle_matches, per_station[:, stations], math.inf)
            request_of = np.argmin(scores, axis=1)
            score = scores[np.arange(len(idle)), request_of]
            spot_of = np.full(len(idle), NONE, dtype=np.int64)
            bucket_xy = legs.spot_xy[spots]
            if carried < 0:
                fetch = handling + distances(here[None, :], bucket_xy)[0] / speed
            else:
                # Store the carried bucket on the way, at the free spot that makes the detour shortest: the
                # set-down and the pickup are counted once in the base and once more in the detour.
                free = view.storage.free_spots()
                fetch = np.full(len(idle), math.inf)
                if free:
                    spot_xy = legs.spot_xy[free]
                    to_spot = distances(here[None, :], spot_xy)[0] / speed
                    detour = 2 * handling + to_spot[None, :] + distances(bucket_xy, spot_xy) / speed
                    best_free = np.argmin(detour, axis=1)
                    fetch = 2 * handling + detour[np.arange(len(idle)), best_free]
                    spot_of = np.asarray(free, dtype=np.int64)[best_free]
            totals = fetch + score
            k = int(np.argmin(totals))
            if totals[k] < best_time:
                best_bucket, best_request, best_spot = idle[k], int(request_of[k]), int(spot_of[k])

        if best_request == NONE:
            best_request = 0  # no bucket matches: the head request is taken anyway, with no bucket
        if carried < 0:
            if best_bucket == NONE:
                view.requeue_request(best_request)
                return None
            return view.claim_delivery(best_bucket, best_request)
        if best_bucket == carried:
            task = view.claim_carried_delivery(robot, best_request)
            if task is None:
                raise RuntimeError("the greedy world's view refused a delivery with the carried bucket")
            return task
        # Another bucket (claimed only at the next request, after a fresh search) or none: store first.
        view.requeue_request(best_request)
        return self._store(robot, best_spot if best_bucket != NONE else self._closest_free_spot(robot))

    # ---- section 8.4: letter-station trip
    def _letter_trip(self, robot: int, idle_by_release: list[int]) -> Task | None:
        """A letter-station trip, a store of a full carried bucket, or None (nothing claimed)."""
        view = self.graph
        carried = view.carried_bucket(robot)
        if carried < 0 and not idle_by_release:
            return None  # nothing to fetch a bundle with, and nothing claimed either way
        bundles = view.letter_manager.available
        if not bundles:
            return None
        bundle_size = view.config.bundle_size
        inventory = view.inventory
        if carried >= 0 and not inventory.has_room_for(carried, bundle_size):
            return self._store(robot, self._closest_free_spot(robot))
        idle: list[int] = []
        if carried < 0:
            idle = [b for b in idle_by_release if inventory.has_room_for(b, bundle_size)]
            if not idle:
                return None  # decided before any estimate: the common case of a crowded run
        legs = self._legs
        stations = np.array([b.station for b in bundles], dtype=np.intp)
        queue = self._queues(legs.letter_centres, view.config.letter_to_bucket_time)  # per station
        speed = view.config.max_velocity
        here = view.robot_positions[robot]
        if carried >= 0:
            current = view.current_waypoint(robot)
            # The reference measures from the current waypoint and would fail without one (which seems
            # never to happen); the robot's own centre is the nearest stand-in.
            origin = here if current is None else self._xy(current)
            to_centre = distances(origin[None, :], legs.letter_centre_xy)[0] / speed
            return view.claim_carried_bundle(robot, int(np.argmin(np.maximum(to_centre, queue)[stations])))
        spots = legs.bucket_spots(view, idle)
        fetch = distances(here[None, :], legs.spot_xy[spots])[0] / speed
        totals = fetch[:, None] + np.maximum(legs.spot_to_letter_s[spots], queue[None, :])[:, stations]
        row, col = np.unravel_index(int(np.argmin(totals)), totals.shape)  # row-major: bucket, then bundle
        return view.claim_bundle(idle[int(row)], int(col))

    # ---- sections 8.5 and 8.6: storing and random small moves
    def _out_of_the_way(self, robot: int) -> Task:
        """Store a carried bucket at the closest free spot; an empty robot moves a little, off the edges."""
        if self.graph.carried_bucket(robot) >= 0:
            return self._store(robot, self._closest_free_spot(robot))
        return self._move_a_little(robot)

    def _move_a_little(self, robot: int) -> Roam:
        """An empty robot's random small move, clamped off the map edges (section 8.6)."""
        amplitude, margin, x_high, y_high = self._small_move
        x, y = self.graph.robot_positions[robot].tolist()
        dx, dy = self.rng.random(2).tolist()  # x drawn before y, as in the reference
        x += amplitude * (dx - 0.5)
        y += amplitude * (dy - 0.5)
        # Raise to the margin first, then lower: on a map narrower than two margins the far bound wins.
        return Roam(min(max(x, margin), x_high), min(max(y, margin), y_high))

    def _closest_free_spot(self, robot: int) -> int:
        """The free spot whose waypoint is nearest the robot; on a tie the first in free-spot order."""
        view = self.graph
        free = view.storage.free_spots()
        if not free:
            raise RuntimeError("no free storage spot: the greedy world keeps one per bucket (section 8.5)")
        spot_xy = self._legs.spot_xy[free]
        return int(free[int(np.argmin(distances(view.robot_positions[robot][None, :], spot_xy)[0]))])

    def _store(self, robot: int, spot: int) -> StoreBucket:
        if self._reserved_spot[robot] != NONE:
            # The reference would free a wrong entry and keep the old spot (section 8.7); it never gets here
            # because every set-down and abort clears the reservation.
            raise RuntimeError(
                f"robot {robot} is sent to store while it holds spot {self._reserved_spot[robot]}"
            )
        task = self.graph.claim_spot(robot, spot)
        self._reserved_spot[robot] = spot
        return task

    # ---- section 8.7: bookkeeping at the robots' events
    def bucket_picked_up(self, robot: int, bucket: int) -> None:
        """The bucket's spot is free at once (the simple world frees it only when the station task ends)."""
        self.graph.release_spot(bucket)

    def bucket_set_down(self, robot: int, bucket: int, spot: int) -> None:
        """The bucket is idle again, at the back of the idle order; the robot's reservation is done."""
        if self._reserved_spot[robot] != spot:
            raise RuntimeError(
                f"robot {robot} set bucket {bucket} down at spot {spot}, not at its reserved spot "
                f"{self._reserved_spot[robot]}"
            )
        self._reserved_spot[robot] = NONE
        self.graph.release_bucket(bucket)

    def task_aborted(self, robot: int, task: Task) -> None:
        """Give back the task's claims: its bucket if left behind, its reserved spot, its request or bundle.

        The reference gives a request or bundle back only when the robot still carries a bucket (that,
        for a request, holds a matching letter); after a failed pickup it carries none, so the request or
        bundle is lost unless ``lose_request_on_failed_pickup`` is false. (The reference tests the word's
        letter by object identity, which no bucket's letter can pass; this tests it by kind and colour.
        Both only matter with a bucket carried at an abort, which this allocator's tasks never have.)
        """
        view = self.graph
        carried = view.carried_bucket(robot)
        if isinstance(task, DeliverLetter | FetchBundle) and carried == NONE:
            view.release_bucket(task.bucket)
        if self._reserved_spot[robot] != NONE:
            if isinstance(task, StoreBucket):
                view.release_spot(task.bucket)
            self._reserved_spot[robot] = NONE
        give_back = not self.params.lose_request_on_failed_pickup
        if isinstance(task, DeliverLetter):
            if give_back or (carried != NONE and view.inventory.counts[carried, task.request.letter] > 0):
                view.give_back_request(task.request)
        elif isinstance(task, FetchBundle) and (give_back or carried != NONE):
            view.give_back_bundle(task.bundle)

    # ---- estimates
    def _any_requested(self, buckets: list[int]) -> bool:
        """Whether any of the buckets holds a letter that some open request asks for."""
        view = self.graph
        present = view.inventory.counts[buckets] > 0
        return bool((present & (view.word_manager.requested_letters > 0)).any())

    def _xy(self, waypoint: int) -> FloatArray:
        return np.asarray(self.graph.waypoint_position(waypoint), dtype=np.float64)

    def _queues(self, centres: list[int], transfer_s: float) -> FloatArray:
        """Each station's queue estimate (n_stations,) in s: ((transfer + gap) / top speed) k^power.

        ``centres`` are the stations' centre waypoints, and k is the robots whose current waypoint is the
        centre: robots on their way past the approach point and the one parked there.
        """
        view = self.graph
        config = view.config
        gap = self.params.queue_gap_robot_diameters * 2 * config.robot_radius
        per_robot = (transfer_s + gap) / config.max_velocity
        power = self.params.queue_power
        return np.array([per_robot * view.robots_at_waypoint(c) ** power for c in centres], dtype=np.float64)
