"""What a state feature or a task allocator sees of the running simulation: typed views (Protocols).

A state feature's ``observe`` gets a :class:`StateView`; a task allocator gets an :class:`AllocatorView`,
the same view plus the claims that hand out work. They are structural types: the core's object has more
(the fleet, the executor, the world's managers), but a plugin that uses only what is declared here keeps
working whatever the core's internals become, and its type checker tells it when it strays.

Everything is read as it is now: arrays are views into kernel or world memory that change as the run
goes on, so copy what you keep, and never write to them. Indices are the core's: robots ``0 ..
robot_count - 1``, buckets and stations by their position in the arrays below, letters as packed codes
(:data:`~ei_framework.world.letters.Letter`). Lengths are map units, angles radians, times seconds.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Protocol, runtime_checkable

import numpy as np
import numpy.typing as npt

from ei_framework.api.tasks import DeliverLetter, FetchBundle, Roam, StoreBucket, Task
from ei_framework.world.config import WorldConfig
from ei_framework.world.letters import Letter
from ei_framework.world.orders import AvailableBundle, OpenRequest

FloatArray = npt.NDArray[np.float64]


class InventoryView(Protocol):
    """What every bucket holds."""

    @property
    def counts(self) -> npt.NDArray[np.int64]:
        """Copies per (bucket, letter), shape (buckets, 416), read-only."""
        ...

    @property
    def capacity(self) -> int:
        """Letters a bucket holds at most."""
        ...

    def letters_in(self, bucket: int, /) -> list[Letter]:
        """Distinct letters present in a bucket, in ascending code order."""
        ...

    def has_room_for(self, bucket: int, n_letters: int, /) -> bool:
        """Whether a bucket can take ``n_letters`` more letters."""
        ...


class WordManagerView(Protocol):
    """The letters word stations still need brought to them (the reference's word manager)."""

    @property
    def open_requests(self) -> list[OpenRequest]:
        """Unclaimed requests in list order (a copy); the order is random, as the reference's."""
        ...

    @property
    def has_open_requests(self) -> bool:
        """Whether any request is unclaimed, without copying the list."""
        ...

    def first_request_for(self, letter: Letter, /) -> int:
        """Index into ``open_requests`` of the first request for a letter, -1 if there is none."""
        ...

    @property
    def requested_letters(self) -> npt.NDArray[np.int64]:
        """Open requests per letter code, shape (416,), read-only: whole buckets can be tested at once."""
        ...


class LetterManagerView(Protocol):
    """The bundles letter stations offer (the reference's letter manager)."""

    @property
    def available(self) -> list[AvailableBundle]:
        """Unclaimed bundles waiting at letter stations, in list order (a copy)."""
        ...


class StationView(Protocol):
    """How busy one word or letter station is."""

    @property
    def pending_requests(self) -> int:
        """Requests waiting in the station's queue, not counting the one in service."""
        ...

    @property
    def busy(self) -> bool:
        """Whether a transfer is in progress."""
        ...


class StorageView(Protocol):
    """The storage spots and which are free."""

    def free_spots(self) -> list[int]:
        """Free spots in the world's order.

        The simple world lists them oldest first (its reference stores a returning bucket at the oldest);
        the greedy world in spot order, which decides ties of its closest free spot.
        """
        ...

    def position(self, spot: int, /) -> FloatArray:
        """Centre of a spot, shape (2,)."""
        ...

    @property
    def n_spots(self) -> int:
        """Storage spots in all, free or taken (spots are 0 .. n_spots - 1)."""
        ...


@runtime_checkable
class StateView(Protocol):
    """The simulation as a state feature observes it: robots, buckets, orders, stations and storage."""

    # ---- robots
    @property
    def robot_count(self) -> int:
        """Robots in the fleet."""
        ...

    @property
    def robot_positions(self) -> FloatArray:
        """Robot centres, shape (robots, 2)."""
        ...

    @property
    def robot_headings(self) -> FloatArray:
        """Robot headings, shape (robots,); 0 is +x, counter-clockwise positive."""
        ...

    def carried_bucket(self, robot: int, /) -> int:
        """The bucket a robot carries, -1 if none."""
        ...

    def task_of(self, robot: int, /) -> Task | None:
        """The robot's current task; None before its first and between two tasks."""
        ...

    # ---- buckets
    @property
    def bucket_positions(self) -> FloatArray:
        """Bucket centres, shape (buckets, 2)."""
        ...

    @property
    def bucket_busy(self) -> npt.NDArray[np.bool_]:
        """Per bucket: claimed by a task, from the claim until it is set down in storage again."""
        ...

    def idle_stored_buckets(self) -> list[int]:
        """Unclaimed buckets resting in storage, in bucket order."""
        ...

    def idle_stored_buckets_by_release(self) -> list[int]:
        """The same buckets, longest idle first (the reference's order for choosing one to refill)."""
        ...

    # ---- stock, orders, stations, storage
    @property
    def inventory(self) -> InventoryView:
        """What every bucket holds."""
        ...

    @property
    def word_manager(self) -> WordManagerView:
        """Open letter requests of the word stations."""
        ...

    @property
    def letter_manager(self) -> LetterManagerView:
        """Bundles offered by the letter stations."""
        ...

    @property
    def word_stations(self) -> Sequence[StationView]:
        """Word (pick) stations, by index."""
        ...

    @property
    def letter_stations(self) -> Sequence[StationView]:
        """Letter (replenishment) stations, by index."""
        ...

    @property
    def word_station_xy(self) -> FloatArray:
        """Word station centres, shape (word stations, 2)."""
        ...

    @property
    def letter_station_xy(self) -> FloatArray:
        """Letter station centres, shape (letter stations, 2)."""
        ...

    @property
    def storage(self) -> StorageView:
        """Storage spots."""
        ...

    @property
    def config(self) -> WorldConfig:
        """The world's parameters (map size, radii, speeds, service times)."""
        ...


@runtime_checkable
class AllocatorView(StateView, Protocol):
    """A :class:`StateView` plus the claims: the only way an allocator changes the warehouse.

    Each claim marks what it takes (bucket, request, bundle, spot) so that no two robots are ever sent
    for the same one, and returns the task to hand back from ``next_task``.
    """

    def claim_delivery(self, bucket: int, request_index: int, /) -> DeliverLetter:
        """An idle stored bucket and ``open_requests[request_index]``, for a word-station trip."""
        ...

    def claim_bundle(self, bucket: int, bundle_index: int, /) -> FetchBundle:
        """An idle stored bucket and ``available[bundle_index]``, for a letter-station trip."""
        ...

    def claim_carried_delivery(self, robot: int, request_index: int, /) -> DeliverLetter | None:
        """A request for a trip with the carried bucket; None (nothing claimed) if no spot is free."""
        ...

    def claim_carried_bundle(self, robot: int, bundle_index: int, /) -> FetchBundle | None:
        """A bundle for a trip with the carried bucket; None (nothing claimed) if no spot is free."""
        ...

    def claim_oldest_spot(self, robot: int, /) -> StoreBucket | None:
        """The oldest free spot for the robot's bucket (the reference's rule); None if none is free."""
        ...

    def claim_spot(self, robot: int, spot: int, /) -> StoreBucket:
        """A given free spot for the robot's bucket (allocators that store by distance)."""
        ...

    def roam(self, rng: np.random.Generator, near: npt.ArrayLike | None = None, within: float = ...) -> Roam:
        """A point to get out of the way: uniform where a robot centre fits, within ``within`` of ``near``."""
        ...

    # ---- giving back: allocators that keep the reference greedy world's books (docs/greedy-world.md 8.7)
    def requeue_request(self, request_index: int, /) -> OpenRequest:
        """Move ``open_requests[request_index]`` to the end of the list, unclaimed; returns it.

        The greedy reference takes the request it chose off the list and appends it again when it cannot
        serve it now, so each failed search rotates that request to the back.
        """
        ...

    def give_back_request(self, request: OpenRequest, /) -> None:
        """Offer a claimed request again (an aborted task's), at the end of the list."""
        ...

    def give_back_bundle(self, bundle: AvailableBundle, /) -> None:
        """Offer a claimed bundle again, at the end of the list."""
        ...

    def release_bucket(self, bucket: int, /) -> None:
        """A claimed bucket is idle again (set down, or its pickup failed), at the back of the idle order."""
        ...

    def release_spot(self, bucket: int, /) -> int:
        """Free the storage spot a bucket holds; returns the spot.

        The simple world's core calls it when a station task ends; the greedy world's allocator calls it
        at the pickup, when the reference frees the spot.
        """
        ...


@runtime_checkable
class WaypointView(Protocol):
    """What an allocator reads of the waypoint graph, in worlds that have one (``docs/greedy-world.md``).

    The greedy reference's estimates measure straight lines between waypoints and count robots per
    waypoint, so an allocator after it needs these facts beside the :class:`AllocatorView`; the
    simple world has no graph and does not provide them. Waypoints, spots, buckets and stations are
    indices (spots as in :class:`StorageView`).
    """

    def current_waypoint(self, robot: int, /) -> int | None:
        """The waypoint the robot drives to or stands at; None during a free move and before its first route.

        Why: a carried bucket's delivery is scored from it and is no candidate without one (8.3), and a
        letter-station trip with the carried bucket measures its leg from it (8.4).
        """
        ...

    def robots_at_waypoint(self, waypoint: int, /) -> int:
        """Robots whose current waypoint is ``waypoint`` (driving to it or standing at it).

        Why: the queue estimate of a station grows with the square of this count at its centre (8.3, 8.4).
        """
        ...

    def waypoint_position(self, waypoint: int, /) -> FloatArray:
        """Position of a waypoint, map units, shape (2,).

        Why: the estimates' legs run between waypoints (bucket, spot, station centre), not between the
        objects' centres, which stand only near them (8.3-8.5).
        """
        ...

    def spot_waypoint(self, spot: int, /) -> int:
        """The waypoint of a storage spot.

        Why: storing on the way measures robot to spot and spot to the next bucket at this waypoint (8.3),
        and the closest free spot is the one whose waypoint is nearest the robot (8.5).
        """
        ...

    def bucket_waypoint(self, bucket: int, /) -> int:
        """The waypoint a bucket stands on in storage; ValueError for a bucket that is not in storage.

        Why: an idle bucket's legs, to the robot and to a station, start there (8.3, 8.4).
        """
        ...

    def bucket_waypoints(self, buckets: Sequence[int], /) -> npt.NDArray[np.int64]:
        """:meth:`bucket_waypoint` of each bucket, in the order given; ValueError if one is not in storage.

        Why: a search scores every idle bucket at once, and one call is cheaper than one per bucket.
        """
        ...

    def word_station_waypoint(self, station: int, /) -> int:
        """The centre waypoint of a word station.

        Why: a delivery's leg ends there and its queue is counted there (8.3).
        """
        ...

    def letter_station_waypoint(self, station: int, /) -> int:
        """The centre waypoint of a letter station.

        Why: a letter-station trip's leg ends there and its queue is counted there (8.4).
        """
        ...
