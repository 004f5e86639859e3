"""A tiny hand-made greedy warehouse for allocator tests: one object, an AllocatorView and a WaypointView.

Every position, list and count is set by the test, so each expected choice can be worked out by hand. The
storage is the real :class:`~ei_framework.world.greedy_storage.GreedyStorage`; the request and bundle lists,
the idle order, the robots' current waypoints and the per-waypoint robot counts are plain Python. The
claims keep the books as the greedy world's view will: a carried bucket holds no spot, and claiming a spot
reserves it for the carried bucket at once.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ei_framework.api import (
    ALLOCATORS,
    AvailableBundle,
    DeliverLetter,
    FetchBundle,
    OpenRequest,
    StoreBucket,
    Task,
    build_params,
)
from ei_framework.world.config import WorldConfig
from ei_framework.world.greedy_storage import GreedyStorage
from ei_framework.world.inventory import Inventory
from ei_framework.world.letters import N_LETTER_TYPES, Letter, encode

CONFIG = WorldConfig()
"""The default world: r = 4, v = 50, pickup/setdown 0.5 s, word transfer 2 s, letter transfer 3 s, bundle 4,
bucket capacity 52. So a word station's queue costs (2 + 40) / 50 = 0.84 s per robot squared, a letter
station's (3 + 40) / 50 = 0.86 s."""


def letter(character: str) -> Letter:
    """A letter of colour 0."""
    return encode(character, 0)


class Requests:
    """The word manager's open requests, as the view declares them."""

    def __init__(self, requests: list[OpenRequest]) -> None:
        self.items = list(requests)

    @property
    def open_requests(self) -> list[OpenRequest]:
        return list(self.items)

    @property
    def has_open_requests(self) -> bool:
        return bool(self.items)

    def first_request_for(self, wanted: Letter) -> int:
        return next((k for k, r in enumerate(self.items) if r.letter == wanted), -1)

    @property
    def requested_letters(self) -> np.ndarray:
        return np.bincount([r.letter for r in self.items], minlength=N_LETTER_TYPES).astype(np.int64)


class Bundles:
    """The letter manager's offered bundles."""

    def __init__(self, bundles: list[AvailableBundle]) -> None:
        self.items = list(bundles)

    @property
    def available(self) -> list[AvailableBundle]:
        return list(self.items)


@dataclass
class Station:
    pending_requests: int = 0
    busy: bool = False


@dataclass
class Scene:
    """The warehouse: waypoints are the word-station centres, the letter-station centres, the spots, then
    any extra aisle waypoints, in that order.

    Attributes:
        robots: Robot centres.
        word_stations, letter_stations: Station centres (their centre waypoints are at the same points).
        spots: Storage spot positions (their waypoints too).
        buckets: The spot each bucket starts on, bucket by bucket.
        aisles: Extra waypoints, for robots' current waypoints.
        idle: The idle order, longest idle first (default: bucket order).
    """

    robots: list[tuple[float, float]]
    spots: list[tuple[float, float]]
    buckets: list[int]
    word_stations: list[tuple[float, float]] = field(default_factory=lambda: [(195.0, 150.0)])
    letter_stations: list[tuple[float, float]] = field(default_factory=lambda: [(5.0, 150.0)])
    aisles: list[tuple[float, float]] = field(default_factory=list)
    idle: list[int] | None = None


class FakeView:
    """An AllocatorView and WaypointView over a :class:`Scene`, recording the claims made through it."""

    def __init__(self, scene: Scene) -> None:
        self.config = CONFIG
        self._robots = np.array(scene.robots, dtype=np.float64).reshape(-1, 2)
        self.word_station_xy = np.array(scene.word_stations, dtype=np.float64).reshape(-1, 2)
        self.letter_station_xy = np.array(scene.letter_stations, dtype=np.float64).reshape(-1, 2)
        n_word, n_letter, n_spots = len(scene.word_stations), len(scene.letter_stations), len(scene.spots)
        self._waypoints = np.array(
            [*scene.word_stations, *scene.letter_stations, *scene.spots, *scene.aisles], dtype=np.float64
        ).reshape(-1, 2)
        self._first_letter_station, self._first_spot = n_word, n_word + n_letter
        self._first_aisle = n_word + n_letter + n_spots
        self.storage = GreedyStorage(self._waypoints[self._first_spot : self._first_aisle], scene.buckets)
        n_buckets = len(scene.buckets)
        self.inventory = Inventory(n_buckets, CONFIG.bucket_capacity)
        self.word_manager = Requests([])
        self.letter_manager = Bundles([])
        self.word_stations = [Station() for _ in range(n_word)]
        self.letter_stations = [Station() for _ in range(n_letter)]
        self.idle = list(range(n_buckets)) if scene.idle is None else list(scene.idle)
        self.carrying = np.full(len(self._robots), -1, dtype=np.int64)
        self.current = [None] * len(self._robots)  # type: list[int | None]
        self.robots_at = np.zeros(len(self._waypoints), dtype=np.int64)
        self.claims: list[tuple] = []

    # ---- setting the scene
    def stock(self, bucket: int, *characters: str, copies: int = 4) -> None:
        """Put ``copies`` of each letter into a bucket."""
        for character in characters:
            self.inventory.add(bucket, letter(character), copies)

    def fill(self, bucket: int, n_letters: int, character: str = "z") -> None:
        """Load a bucket with ``n_letters`` filler letters (for the room rule)."""
        self.inventory.add(bucket, letter(character), n_letters)

    def request(self, character: str, station: int = 0) -> OpenRequest:
        return OpenRequest(letter(character), station)

    def set_requests(self, *requests: OpenRequest) -> None:
        self.word_manager.items = list(requests)

    def set_bundles(self, *bundles: AvailableBundle) -> None:
        self.letter_manager.items = list(bundles)

    def aisle(self, k: int) -> int:
        """Waypoint index of the scene's k-th aisle waypoint."""
        return self._first_aisle + k

    def give(self, robot: int, bucket: int) -> None:
        """The robot carries ``bucket``, already out of storage (its spot freed, as after a pickup)."""
        if bucket in self.idle:
            self.idle.remove(bucket)
        if self.storage.spot_of(bucket) is not None:
            self.storage.release(bucket)
        self.carrying[robot] = bucket

    # ---- the robot's events, as the greedy world's executor will report them
    def pick_up(self, allocator, robot: int, bucket: int) -> None:
        self.carrying[robot] = bucket
        allocator.bucket_picked_up(robot, bucket)

    def set_down(self, allocator, robot: int, spot: int) -> None:
        bucket = int(self.carrying[robot])
        self.storage.set_down(bucket, spot)
        self.carrying[robot] = -1
        allocator.bucket_set_down(robot, bucket, spot)

    # ---- StateView
    @property
    def robot_count(self) -> int:
        return len(self._robots)

    @property
    def robot_positions(self) -> np.ndarray:
        return self._robots

    @property
    def robot_headings(self) -> np.ndarray:
        return np.zeros(len(self._robots))

    def carried_bucket(self, robot: int) -> int:
        return int(self.carrying[robot])

    def task_of(self, robot: int) -> Task | None:
        return None

    @property
    def bucket_positions(self) -> np.ndarray:
        """Stored buckets on their spots, carried ones under their robots (the allocator does not read it)."""
        xy = np.full((self.inventory.n_buckets, 2), np.nan)
        for bucket in range(self.inventory.n_buckets):
            spot = self.storage.spot_of(bucket)
            xy[bucket] = self.storage.position(spot) if spot is not None else xy[bucket]
        for robot, bucket in enumerate(self.carrying):
            if bucket >= 0:
                xy[bucket] = self._robots[robot]
        return xy

    @property
    def bucket_busy(self) -> np.ndarray:
        busy = np.ones(self.inventory.n_buckets, dtype=bool)
        busy[self.idle] = False
        return busy

    def idle_stored_buckets(self) -> list[int]:
        return sorted(self.idle)

    def idle_stored_buckets_by_release(self) -> list[int]:
        return list(self.idle)

    # ---- claims
    def claim_delivery(self, bucket: int, request_index: int) -> DeliverLetter:
        self.idle.remove(bucket)
        request = self.word_manager.items.pop(request_index)
        self.claims.append(("delivery", bucket, request))
        return DeliverLetter(bucket, request)

    def claim_bundle(self, bucket: int, bundle_index: int) -> FetchBundle:
        self.idle.remove(bucket)
        bundle = self.letter_manager.items.pop(bundle_index)
        self.claims.append(("bundle", bucket, bundle))
        return FetchBundle(bucket, bundle)

    def claim_carried_delivery(self, robot: int, request_index: int) -> DeliverLetter | None:
        request = self.word_manager.items.pop(request_index)
        self.claims.append(("carried delivery", robot, request))
        return DeliverLetter(self.carried_bucket(robot), request)

    def claim_carried_bundle(self, robot: int, bundle_index: int) -> FetchBundle | None:
        bundle = self.letter_manager.items.pop(bundle_index)
        self.claims.append(("carried bundle", robot, bundle))
        return FetchBundle(self.carried_bucket(robot), bundle)

    def claim_oldest_spot(self, robot: int) -> StoreBucket | None:
        raise AssertionError("the greedy reference stores at the closest spot, never the oldest")

    def claim_spot(self, robot: int, spot: int) -> StoreBucket:
        bucket = self.carried_bucket(robot)
        self.storage.reserve(bucket, spot)
        self.claims.append(("spot", robot, spot))
        return StoreBucket(bucket, spot)

    def roam(self, rng, near=None, within=0.0):
        raise AssertionError("the greedy reference draws its own small moves")

    def requeue_request(self, request_index: int) -> OpenRequest:
        request = self.word_manager.items.pop(request_index)
        self.word_manager.items.append(request)
        return request

    def give_back_request(self, request: OpenRequest) -> None:
        self.word_manager.items.append(request)

    def give_back_bundle(self, bundle: AvailableBundle) -> None:
        self.letter_manager.items.append(bundle)

    def release_bucket(self, bucket: int) -> None:
        assert bucket not in self.idle, f"bucket {bucket} released twice"
        self.idle.append(bucket)

    def release_spot(self, bucket: int) -> int:
        return self.storage.release(bucket)

    # ---- WaypointView
    def current_waypoint(self, robot: int) -> int | None:
        return self.current[robot]

    def robots_at_waypoint(self, waypoint: int) -> int:
        return int(self.robots_at[waypoint])

    def waypoint_position(self, waypoint: int) -> np.ndarray:
        return self._waypoints[waypoint]

    def spot_waypoint(self, spot: int) -> int:
        return self._first_spot + spot

    def bucket_waypoint(self, bucket: int) -> int:
        spot = self.storage.stored_spot(bucket)
        if spot is None:
            raise ValueError(f"bucket {bucket} is not in storage")
        return self._first_spot + spot

    def bucket_waypoints(self, buckets) -> np.ndarray:
        return np.array([self.bucket_waypoint(b) for b in buckets], dtype=np.int64)

    def word_station_waypoint(self, station: int) -> int:
        return station

    def letter_station_waypoint(self, station: int) -> int:
        return self._first_letter_station + station


def allocator_for(view: FakeView, seed: int = 0, **params: object):
    """The greedy_reference allocator on a fake view, built as a run builds it."""
    cls = ALLOCATORS.get("greedy_reference")
    return cls(build_params(cls, "allocator", dict(params)), view, np.random.default_rng(seed))
