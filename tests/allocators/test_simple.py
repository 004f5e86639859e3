"""The reference allocator (BucketbotManagerExample) on hand-built scenes: roam goals and bucket orders."""

from __future__ import annotations

import numpy as np
import pytest

from ei_framework import _kernel
from ei_framework.api import ALLOCATORS, ConfigError, build_params
from ei_framework.sim.motion import MotionConfig, fleet_params
from ei_framework.sim.tasks import Roam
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
        robots,
        np.full(1, world.robot_radius),
        np.ascontiguousarray(warehouse.bucket_positions),
        np.full(world.n_buckets, world.bucket_radius),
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
