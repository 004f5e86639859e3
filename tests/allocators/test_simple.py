"""The reference allocator (BucketbotManagerExample) on hand-built scenes: roam goals and bucket orders."""

from __future__ import annotations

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

# The reference world's numbers, written out rather than read from the config: robot radius 4 on a
# 200 x 300 map, so a robot centre can be anywhere in [4, 196] x [4, 296].
R, W, H = 4.0, 200.0, 300.0


def scene(seed: int = 0):
    """A reference warehouse after its first manager round, one robot at the map centre, and the simple
    allocator on it."""
    world = WorldConfig()
    warehouse = build_warehouse(world, np.random.default_rng(seed))
    warehouse.settle()  # the words and bundles of the managers' first round
    robots = np.array([[100.0, 150.0]])
    fleet = _kernel.Fleet(
        fleet_params(world, MotionConfig(), dt=1 / 60, seed=seed),
        _kernel.Discs(robots, np.full(1, world.robot_radius)),
        _kernel.Discs(warehouse.bucket_positions, np.full(world.n_buckets, world.bucket_radius)),
    )
    state = WarehouseState(warehouse, fleet)
    cls = ALLOCATORS.get("simple")
    allocator = cls(build_params(cls, "allocator", {}), state, np.random.default_rng(seed))
    return state, allocator


def nothing_to_do(state: WarehouseState) -> None:
    """Fill every bucket with a letter no request wants, so neither a delivery nor a refill is possible."""
    requested = {r.letter for r in state.warehouse.word_manager.open_requests}
    useless = next(letter for letter in range(416) if letter not in requested)
    inventory = Inventory(state.config.n_buckets, state.config.bucket_capacity)
    for bucket in range(state.config.n_buckets):
        inventory.add(bucket, useless, state.config.bucket_capacity)
    state.warehouse.inventory = inventory


def test_roam_goals_are_uniform_over_where_a_robot_centre_can_be():
    state, allocator = scene()
    nothing_to_do(state)
    goals = []
    for _ in range(4000):
        task = allocator.next_task(0)
        assert isinstance(task, Roam)
        goals.append((task.x, task.y))
    x, y = np.array(goals).T
    assert x.min() >= R and x.max() <= W - R
    assert y.min() >= R and y.max() <= H - R
    # The draw reaches both bounds: with 4000 uniform points the nearest lies within 1 of each edge
    # unless the distribution stops short (chance about exp(-4000/192) per edge).
    assert x.min() < R + 1 and x.max() > W - R - 1
    assert y.min() < R + 1 and y.max() > H - R - 1
    # Uniform, not bunched: each quarter of either range holds a quarter of the goals (sd 0.7 %).
    for values, low, high in ((x, R, W - R), (y, R, H - R)):
        counts, _ = np.histogram(values, bins=4, range=(low, high))
        np.testing.assert_allclose(counts / len(values), 0.25, atol=0.03)


def test_roam_goals_near_the_walls_are_not_an_option():
    with pytest.raises(ConfigError, match="reachable_roam_goals"):
        build_params(ALLOCATORS.get("simple"), "allocator", {"reachable_roam_goals": True})


def stock(state: WarehouseState, contents: dict[int, list[int]]) -> None:
    """Replace the inventory: bucket b holds one copy of each letter in contents[b], nothing else."""
    inventory = Inventory(state.config.n_buckets, state.config.bucket_capacity)
    for bucket, letters in contents.items():
        for letter in letters:
            inventory.add(bucket, letter, 1)
    state.warehouse.inventory = inventory


def test_refills_take_buckets_in_the_order_they_last_became_idle():
    state, allocator = scene()
    # Buckets 0, 3 and 7 go out on trips (in that order) and come back 7 first, then 3, then 0.
    for bucket in (0, 3, 7):
        state.claim_bundle(bucket, 0)
    for bucket in (7, 3, 0):
        state.release_bucket(bucket)
    others = [b for b in range(68) if b not in (0, 3, 7)]
    assert state.idle_stored_buckets_by_release() == [*others, 7, 3, 0]
    # Only those three have room for a bundle (the rest are full), and nothing can be delivered.
    requested = {r.letter for r in state.warehouse.word_manager.open_requests}
    useless = next(letter for letter in range(416) if letter not in requested)
    stock(state, {b: [useless] * 52 for b in others})
    chosen = []
    for _ in range(3):
        task = allocator.next_task(0)
        assert isinstance(task, FetchBundle)
        chosen.append(task.bucket)
    assert chosen == [7, 3, 0]  # array order would give [0, 3, 7]


def test_deliveries_still_scan_buckets_in_array_order():
    state, allocator = scene()
    for bucket in (0, 3, 7):
        state.claim_bundle(bucket, 0)
    for bucket in (7, 3, 0):
        state.release_bucket(bucket)
    letter = state.warehouse.word_manager.open_requests[0].letter
    stock(state, {7: [letter], 3: [letter], 0: [letter]})
    task = allocator.next_task(0)
    assert isinstance(task, DeliverLetter)
    assert task.bucket == 0


def test_the_idle_order_over_a_run_is_the_order_of_setdowns():
    """Kept apart from the busy flags: a robot whose store task has given way to another one has set its
    bucket down, which sends the bucket to the back. Each kernel event ends at most one robot's store."""
    spec = RunSpec(
        world=WorldConfig(),
        motion=MotionConfig(),
        allocator=PluginChoice("simple", build_params(ALLOCATORS.get("simple"), "allocator", {})),
        method=PluginChoice("original", build_params(METHODS.get("original"), "method", {})),
        robots=20,
        seed=2,
        duration_s=150.0,
        window_s=50.0,
    )
    sim = Simulation(spec)
    order = list(range(68))
    storing: dict[int, int] = {}  # robot -> bucket of its store task, as last seen
    setdowns = []

    def check(s: Simulation) -> None:
        done = []
        for robot, task in enumerate(s.executor.tasks):
            if robot in storing and task != storing[robot]:
                done.append(storing.pop(robot).bucket)
            if isinstance(task, StoreBucket):
                storing[robot] = task
        assert len(done) <= 1
        for bucket in done:
            order.remove(bucket)
            order.append(bucket)
        setdowns.extend(done)
        idle = [b for b in order if not s.state.bucket_busy[b]]
        assert s.state.idle_stored_buckets_by_release() == idle

    sim.run(observer=check)
    assert len(setdowns) > 20
