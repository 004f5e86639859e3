"""The greedy allocator on hand-built scenes, and the storage books over a whole greedy run."""

from __future__ import annotations

from collections import Counter

import numpy as np
import pytest

from ei_framework import _kernel
from ei_framework.api import (
    ALLOCATORS,
    METHODS,
    ConfigError,
    DeliverLetter,
    FetchBundle,
    Roam,
    StoreBucket,
    build_params,
)
from ei_framework.sim.motion import MotionConfig, fleet_params
from ei_framework.sim.run_spec import PluginChoice, RunSpec
from ei_framework.sim.simulation import Simulation
from ei_framework.sim.warehouse_state import WarehouseState
from ei_framework.world.config import WorldConfig
from ei_framework.world.inventory import Inventory
from ei_framework.world.warehouse import build_warehouse

# Buckets 34 and 39 sit in the column x = 150.4, at y = 140.43 and 159.57: mirror images about word
# station 3 at (195, 150), so their bucket-to-station legs are equal and only the robot leg decides.
LOWER, UPPER = 34, 39
STATION = 3


def scene(robot_xy: list[tuple[float, float]], seed: int = 3, **params: object):
    """A reference warehouse after its first manager round, robots where the test puts them, and a greedy
    allocator on it."""
    world = WorldConfig()
    warehouse = build_warehouse(world, np.random.default_rng(seed))
    warehouse.settle()  # the words and bundles of the managers' first round
    robots = np.array(robot_xy, dtype=np.float64)
    fleet = _kernel.Fleet(
        fleet_params(world, MotionConfig(), dt=1 / 60, seed=seed),
        _kernel.Discs(robots, np.full(len(robots), world.robot_radius)),
        _kernel.Discs(warehouse.bucket_positions, np.full(world.n_buckets, world.bucket_radius)),
    )
    state = WarehouseState(warehouse, fleet)
    cls = ALLOCATORS.get("greedy")
    allocator = cls(build_params(cls, "allocator", dict(params)), state, np.random.default_rng(seed))
    return state, allocator


def stock_only(state: WarehouseState, stock: dict[int, list[int]]) -> None:
    """Replace the inventory by one where bucket b holds 4 copies of each letter in stock[b], nothing else."""
    inventory = Inventory(state.config.n_buckets, state.config.bucket_capacity)
    for bucket, letters in stock.items():
        for letter in letters:
            inventory.add(bucket, letter, 4)
    state.warehouse.inventory = inventory


def letter_requested_only_at(state: WarehouseState, station: int) -> int:
    """A letter some open request at ``station`` asks for and no request at another station does."""
    stations_of: dict[int, set[int]] = {}
    for request in state.warehouse.word_manager.open_requests:
        stations_of.setdefault(request.letter, set()).add(request.station)
    letters = [letter for letter, where in stations_of.items() if where == {station}]
    assert letters, "the seed gives no letter requested at exactly this station; pick another seed"
    return letters[0]


@pytest.mark.parametrize(
    ("robot_xy", "expected", "other"),
    [((175.0, 168.0), UPPER, LOWER), ((175.0, 132.0), LOWER, UPPER)],
    ids=["robot-above-takes-upper", "robot-below-takes-lower"],
)
def test_of_two_buckets_holding_the_letter_the_one_closer_to_the_robot_is_taken(robot_xy, expected, other):
    state, allocator = scene([robot_xy], replenish_threshold_s=0.0)
    letter = letter_requested_only_at(state, STATION)
    stock_only(state, {LOWER: [letter], UPPER: [letter]})
    open_before = len(state.warehouse.word_manager.open_requests)

    task = allocator.next_task(0)

    assert isinstance(task, DeliverLetter)
    assert task.bucket == expected
    assert task.request.letter == letter
    assert task.request.station == STATION
    assert state.bucket_busy[expected]
    assert not state.bucket_busy[other]
    assert len(state.warehouse.word_manager.open_requests) == open_before - 1


def test_a_busy_bucket_is_not_taken_even_if_closer():
    state, allocator = scene([(175.0, 168.0)], replenish_threshold_s=0.0)
    letter = letter_requested_only_at(state, STATION)
    stock_only(state, {LOWER: [letter], UPPER: [letter]})
    state.bucket_busy[UPPER] = True

    task = allocator.next_task(0)

    assert isinstance(task, DeliverLetter)
    assert task.bucket == LOWER


def test_a_long_station_queue_tips_the_choice_to_another_station():
    # Bucket 39 holds a letter requested at station 3 only, bucket 34 one requested at station 6 only;
    # the robot is next to 39 and station 3 is the nearer one, until station 3 has a long queue.
    def ask(queue_at_3: int) -> DeliverLetter:
        state, allocator = scene([(175.0, 168.0)], replenish_threshold_s=0.0)
        near = letter_requested_only_at(state, STATION)
        far = letter_requested_only_at(state, 6)
        stock_only(state, {UPPER: [near], LOWER: [far]})
        station = state.warehouse.word_stations[STATION]
        for waiting in range(queue_at_3):
            station.request(100 + waiting, UPPER, near, station.xy, 0.0)
        task = allocator.next_task(0)
        assert isinstance(task, DeliverLetter)
        return task

    assert ask(0).request.station == STATION
    assert ask(30).request.station == 6


def test_carrying_robot_stores_at_the_nearest_free_spot_not_the_oldest():
    state, allocator = scene([(100.0, 63.857142857142854)], replenish_threshold_s=0.0)  # on bucket 12
    stock_only(state, {})  # nothing useful to deliver with
    assert state.fleet.pickup(0, 12, state.config.tolerance)
    storage = state.warehouse.storage
    for bucket in (40, 11, 13):  # spots 40, 11 and 13 become free after the reference's spot 68
        storage.release(bucket)
    state.bucket_busy[[12, 40, 11, 13]] = True
    assert storage.free_spots() == [68, 40, 11, 13]

    task = allocator.next_task(0)

    assert isinstance(task, StoreBucket)
    assert task.bucket == 12
    assert task.spot == 11  # 25.2 from the robot; spot 13 is as far but younger, 68 and 40 far away
    assert storage.free_spots() == [68, 40, 13]


def test_carried_bucket_with_a_requested_letter_is_delivered_directly_and_books_stay_balanced():
    xy = (150.4, 159.57142857142858)  # on bucket 39
    state, allocator = scene([xy], replenish_threshold_s=0.0)
    letter = letter_requested_only_at(state, STATION)
    stock_only(state, {UPPER: [letter], LOWER: [letter]})
    assert state.fleet.pickup(0, UPPER, state.config.tolerance)
    storage = state.warehouse.storage
    storage.release(UPPER)  # the previous station task ended: its spot went back to the FIFO
    state.bucket_busy[UPPER] = True
    free_before = storage.free_spots()

    task = allocator.next_task(0)

    assert isinstance(task, DeliverLetter)
    assert task.bucket == UPPER
    assert task.request.station == STATION
    assert state.bucket_busy[UPPER]
    assert not state.bucket_busy[LOWER]
    held = storage.spot_of(UPPER)
    assert held == free_before[0]  # the oldest free spot is its home for the trip
    assert storage.free_spots() == free_before[1:]
    storage.release(UPPER)  # what the executor does when the trip ends; must not raise
    assert storage.spot_of(UPPER) is None


def test_carried_delivery_can_be_switched_off():
    state, allocator = scene(
        [(150.4, 159.57142857142858)], replenish_threshold_s=0.0, use_carried_bucket=False
    )
    letter = letter_requested_only_at(state, STATION)
    stock_only(state, {UPPER: [letter]})
    assert state.fleet.pickup(0, UPPER, state.config.tolerance)
    state.warehouse.storage.release(UPPER)
    state.bucket_busy[UPPER] = True

    task = allocator.next_task(0)

    assert isinstance(task, StoreBucket)
    assert task.spot == UPPER  # its own cell is free again and nearest


def test_refill_only_when_nothing_can_be_delivered_with_a_zero_threshold():
    state, allocator = scene([(20.0, 150.0)], replenish_threshold_s=0.0)
    assert state.warehouse.letter_manager.available, "the letter stations start stocked"
    letter = letter_requested_only_at(state, STATION)
    stock_only(state, {UPPER: [letter]})
    assert isinstance(allocator.next_task(0), DeliverLetter)

    state2, allocator2 = scene([(20.0, 150.0)], replenish_threshold_s=0.0)
    stock_only(state2, {})
    refill = allocator2.next_task(0)
    assert isinstance(refill, FetchBundle)
    assert state2.bucket_busy[refill.bucket]


def test_refill_below_the_threshold_wins_over_a_delivery():
    state, allocator = scene([(20.0, 150.0)], replenish_threshold_s=1e9)
    letter = letter_requested_only_at(state, STATION)
    stock_only(state, {UPPER: [letter]})
    assert isinstance(allocator.next_task(0), FetchBundle)


def test_with_nothing_to_do_the_robot_makes_a_small_move():
    state, allocator = scene([(100.0, 150.0)], roam_distance=10.0)
    requested = {r.letter for r in state.warehouse.word_manager.open_requests}
    unrequested = next(letter for letter in range(416) if letter not in requested)
    stock_only(state, {b: [unrequested] * 13 for b in range(state.config.n_buckets)})  # full, useless
    task = allocator.next_task(0)
    assert isinstance(task, Roam)
    assert abs(task.x - 100.0) <= 10.0
    assert abs(task.y - 150.0) <= 10.0


def test_small_moves_near_a_corner_are_uniform_over_the_reachable_part_of_the_square():
    # At (10, 290) the square of half-side 20 reaches past the west and north walls; a robot centre can
    # only be in [4, 30] x [270, 296] of it, and goals must be uniform there, not piled on x = 4 or y = 296.
    state, allocator = scene([(10.0, 290.0)], roam_distance=20.0)
    requested = {r.letter for r in state.warehouse.word_manager.open_requests}
    unrequested = next(letter for letter in range(416) if letter not in requested)
    stock_only(state, {b: [unrequested] * 13 for b in range(state.config.n_buckets)})  # full, useless
    goals = []
    for _ in range(3000):
        task = allocator.next_task(0)
        assert isinstance(task, Roam)
        goals.append((task.x, task.y))
    x, y = np.array(goals).T
    assert x.min() >= 4.0 and x.max() <= 30.0 and y.min() >= 270.0 and y.max() <= 296.0
    assert not np.any(x == 4.0) and not np.any(y == 296.0)
    assert x.mean() == pytest.approx(17.0, abs=0.5) and y.mean() == pytest.approx(283.0, abs=0.5)


@pytest.mark.parametrize(("key", "value"), [("replenish_threshold_s", -1.0), ("roam_distance", float("inf"))])
def test_bad_params_are_rejected_naming_the_key(key, value):
    cls = ALLOCATORS.get("greedy")
    with pytest.raises(ConfigError, match=key):
        build_params(cls, "allocator", {key: value})


def test_a_greedy_run_places_letters_and_keeps_the_storage_books():
    world = WorldConfig()
    greedy = ALLOCATORS.get("greedy")
    spec = RunSpec(
        world=world,
        motion=MotionConfig(),
        allocator=PluginChoice("greedy", build_params(greedy, "allocator", {})),
        method=PluginChoice("original", build_params(METHODS.get("original"), "method", {})),
        robots=20,
        seed=1,
        duration_s=150.0,
        window_s=50.0,
    )
    sim = Simulation(spec)
    storage = sim.warehouse.storage
    problems: list[str] = []

    def check(s: Simulation) -> None:
        held = Counter(storage.held_spots())
        free = Counter(storage.free_spots())
        doubly_held = [spot for spot, n in held.items() if n > 1]
        if doubly_held:
            problems.append(f"t={s.fleet.time}: spots held by two buckets: {doubly_held}")
        if set(held) & set(free) or any(n > 1 for n in free.values()):
            problems.append(f"t={s.fleet.time}: a spot is both held and free, or free twice")
        if set(held) | set(free) != set(int(x) for x in storage.spots):
            problems.append(f"t={s.fleet.time}: a spot is neither held nor free")
        carried = {int(b) for b in s.fleet.carrying if b >= 0}
        for bucket in np.flatnonzero(~s.state.bucket_busy):
            if storage.spot_of(int(bucket)) is None or int(bucket) in carried:
                problems.append(f"t={s.fleet.time}: idle bucket {bucket} is not resting in storage")
        if len(problems) > 5:
            raise AssertionError("\n".join(problems))

    summary = sim.run(observer=check)

    assert not problems, "\n".join(problems)
    assert summary["letters_placed"] > 20
    assert summary["dropped_requests"] == 0
    present, created = sim.warehouse.letter_balance()
    assert present == created
    kinds = Counter(type(task).__name__ for task in sim.executor.tasks)
    assert sum(kinds.values()) == spec.robots
