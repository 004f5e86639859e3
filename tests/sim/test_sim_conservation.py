"""Conservation laws checked at every event Python handles (Simulation.run's observer).

Letters: what is in buckets, at stations, in transit and placed equals the initial stock plus the bundles
ever created. Buckets: each is carried by at most one robot and the two carrier arrays agree. Robots stay
on the map. Storage: no spot is held by two buckets, and held + free + reserved-in-flight = registered,
where "in flight" is a StoreBucket task whose bucket has not been set down yet.
"""

from __future__ import annotations

from collections import Counter

import numpy as np
import pytest

from ei_framework.api import StoreBucket
from ei_framework.sim.simulation import Simulation
from ei_framework.sim.steps import SetdownStep
from ei_framework.world.config import WorldConfig
from tests.sim.simkit import make_spec


class InvariantChecker:
    """Observer that checks every invariant and counts how often it ran."""

    def __init__(self) -> None:
        self.calls = 0

    def __call__(self, sim: Simulation) -> None:
        self.calls += 1
        self.letters(sim)
        self.buckets(sim)
        self.robots_on_map(sim)
        self.storage(sim)

    @staticmethod
    def letters(sim: Simulation) -> None:
        present, created = sim.warehouse.letter_balance()
        assert present == created, f"t={sim.fleet.time}: {present} letters present, {created} created"

    @staticmethod
    def buckets(sim: Simulation) -> None:
        carrying = np.asarray(sim.fleet.carrying)
        carriers = np.asarray(sim.fleet.bucket_carriers)
        carried = carrying[carrying >= 0]
        assert len(np.unique(carried)) == len(carried), "a bucket is carried by two robots"
        for robot, bucket in enumerate(carrying):
            if bucket >= 0:
                assert carriers[bucket] == robot
        for bucket, robot in enumerate(carriers):
            if robot >= 0:
                assert carrying[robot] == bucket
        # A carried bucket is where its robot is (pickup snaps onto the centre in a free world).
        for robot, bucket in enumerate(carrying):
            if bucket >= 0:
                offset = np.hypot(*(sim.fleet.bucket_positions[bucket] - sim.fleet.positions[robot]))
                assert offset <= sim.spec.world.tolerance + 1e-9

    @staticmethod
    def robots_on_map(sim: Simulation) -> None:
        world = sim.spec.world
        p = np.asarray(sim.fleet.positions)
        r = world.robot_radius
        assert np.all(p[:, 0] - r >= 0.0) and np.all(p[:, 0] + r <= world.map_width)
        assert np.all(p[:, 1] - r >= 0.0) and np.all(p[:, 1] + r <= world.map_height)
        b = np.asarray(sim.fleet.bucket_positions)
        rb = world.bucket_radius
        assert np.all(b[:, 0] - rb >= 0.0) and np.all(b[:, 0] + rb <= world.map_width)
        assert np.all(b[:, 1] - rb >= 0.0) and np.all(b[:, 1] + rb <= world.map_height)

    @staticmethod
    def storage(sim: Simulation) -> None:
        storage = sim.warehouse.storage
        held = list(storage.held_spots())
        free = storage.free_spots()
        # A store task reserves its spot when assigned and the bucket holds it from its setdown on.
        in_flight = []
        for robot, task in enumerate(sim.executor.tasks):
            if isinstance(task, StoreBucket) and storage.spot_of(task.bucket) is None:
                in_flight.append(task.spot)
                assert sim.fleet.carrying[robot] == task.bucket
        counts = Counter(held + free + in_flight)
        duplicated = [spot for spot, n in counts.items() if n > 1]
        assert not duplicated, f"spots {duplicated} are booked twice (held/free/reserved)"
        assert sorted(counts) == sorted(int(s) for s in storage.spots)
        assert len(held) + len(free) + len(in_flight) == storage.n_spots
        # A bucket set down in storage sits on its spot.
        for bucket in range(sim.spec.world.n_buckets):
            spot = storage.spot_of(bucket)
            if spot is not None and sim.fleet.bucket_carriers[bucket] < 0 and not _away(sim, bucket):
                distance = np.hypot(*(sim.fleet.bucket_positions[bucket] - storage.position(spot)))
                assert distance < sim.spec.world.tolerance / 3.0 + 1e-9


def _away(sim: Simulation, bucket: int) -> bool:
    """Whether a bucket's spot is only held for it while it is out on a station task."""
    for robot, task in enumerate(sim.executor.tasks):
        if getattr(task, "bucket", None) == bucket and not isinstance(task, StoreBucket):
            return sim.fleet.carrying[robot] == bucket or isinstance(sim.executor.current[robot], SetdownStep)
    return False


@pytest.mark.parametrize(
    ("robots", "flags"),
    [
        (20, {}),
        (60, {}),
        (20, {"gothru": True}),
        (60, {"gothru": True}),
        (20, {"no_interaction": True}),
    ],
    ids=["20", "60", "gothru-20", "gothru-60", "no-interaction-20"],
)
def test_conservation_at_every_event(robots, flags):
    spec = make_spec(world=WorldConfig(**flags), robots=robots, duration_s=90.0, window_s=45.0, seed=3)
    sim = Simulation(spec)
    check = InvariantChecker()
    summary = sim.run(observer=check)
    # The observer ran at every step-finishing event at least (the test is not vacuous).
    assert check.calls > robots
    assert summary["letters_placed"] > 0
    # Every placed letter is in exactly one 60-s bin of the letters timeline, which covers the whole run.
    assert summary["letters_timeline_bin_s"] == 60.0
    assert len(summary["letters_timeline"]) == 2  # 90 s: [0, 60) and [60, 90]
    assert sum(summary["letters_timeline"]) == summary["letters_placed"]
    assert min(summary["letters_timeline"]) >= 0
    if flags:
        assert summary["collisions"]["robot"] == 0, "robots collided with each other with interaction off"
    if flags.get("no_interaction"):
        assert summary["collisions"]["bucket"] == 0


def test_the_letters_timeline_after_an_aligned_window_start_is_the_windows_count():
    spec = make_spec(robots=20, duration_s=240.0, window_s=120.0, seed=5)
    summary = Simulation(spec).run()
    timeline = summary["letters_timeline"]
    assert len(timeline) == 4
    assert sum(timeline[2:]) == summary["letters_placed_window"] > 0
