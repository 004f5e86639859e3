"""The greedy world (``world=greedy``, ``docs/greedy-world.md``) run whole: its tasks, books and invariants.

Expansions are checked against waypoint indices worked out by hand from the layout's order (grid row by row,
12 columns and 22 rows, then approach, centre and exit per letter station, then per word station). Whole runs
check at every event what the simple world's conservation tests check, with the greedy world's storage books
in place of the simple world's, plus the route bookkeeping: each robot's current waypoint is counted once in
the graph, and a robot stands where its step says (at its bucket's spot, at the station centre).
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from ei_framework import _kernel
from ei_framework.api import DeliverLetter, FetchBundle, Roam, StoreBucket
from ei_framework.api.errors import ConfigError
from ei_framework.cli.run_config import specs_from_config
from ei_framework.sim.greedy_state import GreedyState
from ei_framework.sim.motion import MotionConfig, fleet_params
from ei_framework.sim.simulation import Simulation
from ei_framework.sim.steps import (
    BundleTransferStep,
    MoveStep,
    PickupStep,
    RouteStep,
    SetdownStep,
    WordTransferStep,
)
from ei_framework.world.config import WorldConfig
from ei_framework.world.orders import AvailableBundle, OpenRequest
from tests.allocators.test_greedy_reference_config import composed
from tests.sim.simkit import comparable
from tests.sim.test_sim_conservation import InvariantChecker

GRID_NODES = 12 * 22
"""Waypoints of the default grid; the station waypoints follow, three per station."""


def greedy_spec(*overrides: str):
    (spec,) = specs_from_config(composed("world=greedy", *overrides))
    return spec


def short_sim(robots: int = 3, seed: int = 0) -> Simulation:
    return Simulation(greedy_spec(f"robots={robots}", f"seed={seed}", "warmup=0", "duration=1", "window=1"))


# ---- expansion of each task kind (section 7)
def test_a_delivery_by_an_empty_robot_routes_to_the_bucket_then_to_the_word_station_centre():
    sim = short_sim()
    state = sim.state
    bucket = 5
    # The bucket's spot waypoint, found by position: grid node (i, j) is at (27.5 + 13 j, 10.5 + 13 i).
    x, y = sim.warehouse.bucket_positions[bucket]
    j, i = round((x - 27.5) / 13), round((y - 10.5) / 13)
    spot_waypoint = 12 * i + j
    request = OpenRequest(letter=7, station=2)
    steps = sim.executor._expand(0, DeliverLetter(bucket, request))
    # Word station 2 is the third after the three letter stations: its centre is the middle of its three.
    centre = GRID_NODES + 3 * 3 + 3 * 2 + 1
    assert steps == [RouteStep(spot_waypoint), PickupStep(bucket), RouteStep(centre), WordTransferStep(2, 7)]
    assert np.allclose(state.layout.positions[centre], (195.0, 300 * 3 / 8))


def test_a_letter_station_trip_ends_with_the_bundle_transfer_at_the_letter_station_centre():
    sim = short_sim()
    bucket = 0
    spot_waypoint = sim.state.bucket_waypoint(bucket)
    assert sim.state.bucket_waypoints([1, bucket]).tolist() == [sim.state.bucket_waypoint(1), spot_waypoint]
    steps = sim.executor._expand(1, FetchBundle(bucket, AvailableBundle(letter=3, station=1)))
    centre = GRID_NODES + 3 * 1 + 1  # letter station 1's centre, at (5, 150)
    assert steps == [
        RouteStep(spot_waypoint),
        PickupStep(bucket),
        RouteStep(centre),
        BundleTransferStep(1, 3),
    ]
    assert np.allclose(sim.state.layout.positions[centre], (5.0, 150.0))


def test_a_trip_with_the_carried_bucket_has_no_pickup_legs():
    sim = short_sim()
    bucket = 4
    state = sim.state
    state.carried_bucket = lambda robot: bucket  # type: ignore[method-assign]  # as if robot 2 carried it
    steps = sim.executor._expand(2, DeliverLetter(bucket, OpenRequest(letter=1, station=6)))
    assert steps == [RouteStep(GRID_NODES + 3 * 3 + 3 * 6 + 1), WordTransferStep(6, 1)]


def test_a_store_routes_to_the_spot_waypoint_and_a_random_move_is_a_free_move():
    sim = short_sim()
    # Spot k is the k-th storage node in waypoint order: spot 0 is grid node (2, 2), spot 7 is (3, 2).
    assert sim.executor._expand(0, StoreBucket(1, 0)) == [RouteStep(12 * 2 + 2), SetdownStep(0)]
    assert sim.executor._expand(0, StoreBucket(1, 7)) == [RouteStep(12 * 3 + 2), SetdownStep(7)]
    assert sim.executor._expand(0, Roam(40.0, 50.0)) == [MoveStep(40.0, 50.0)]


def test_a_transfer_without_a_bucket_aborts_the_task_through_the_allocator():
    sim = short_sim()
    executor, robot = sim.executor, 1
    task = DeliverLetter(3, OpenRequest(letter=2, station=0))
    aborted, asked = [], []
    sim.allocator.task_aborted = lambda r, t: aborted.append((r, t))  # type: ignore[method-assign]
    sim.allocator.next_task = lambda r: asked.append(r) or Roam(50.0, 50.0)  # type: ignore[method-assign]
    executor._next_task = sim.allocator.next_task
    executor.tasks[robot] = task
    assert sim.fleet.carrying[robot] < 0
    executor._start_step(robot, WordTransferStep(0, 2), 0.0)
    assert aborted == [(robot, task)] and asked == []  # the next task comes at the next evaluation
    assert executor.tasks[robot] is None
    assert executor.pickups_aborted == 0  # not a pickup
    assert sim.warehouse.word_stations[0].pending_requests == 0  # nothing was filed with the station
    next_evaluation(sim, robot)
    assert asked == [robot] and executor.tasks[robot] == Roam(50.0, 50.0)


def next_evaluation(sim: Simulation, robot: int) -> None:
    """Advance the kernel to the robot's next event and answer it; it must end the robot's hold at the
    first step (the reference evaluates every robot at every step, the first one min_step long)."""
    event = sim.fleet.advance(1.0, float("inf"), 1.0)
    assert event is not None
    t, who, kind, _, _ = event
    assert (who, kind) == (robot, _kernel.COMMAND_DONE)
    assert t == pytest.approx(sim.fleet.params.min_step)
    sim.executor.step_finished(robot, t)


def test_a_failed_pickup_asks_for_the_next_task_a_step_later_not_in_the_same_instant():
    # Section 7: the driver's pickup state clears its queue on a failure and the robot picks a task at its
    # next evaluation. Asking at once let a robot retry a blocked pickup many times in one instant.
    sim = short_sim()
    executor, robot, bucket = sim.executor, 1, 3
    task = DeliverLetter(bucket, OpenRequest(letter=2, station=0))
    aborted, asked = [], []
    sim.allocator.task_aborted = lambda r, t: aborted.append((r, t))  # type: ignore[method-assign]
    sim.allocator.next_task = lambda r: asked.append(r) or task  # type: ignore[method-assign]
    executor._next_task = sim.allocator.next_task
    executor.tasks[robot] = task
    far = np.linalg.norm(sim.fleet.positions[robot] - sim.fleet.bucket_positions[bucket])
    assert far > sim.spec.world.tolerance  # out of reach: the pickup fails
    executor._start_step(robot, PickupStep(bucket), 0.0)
    assert aborted == [(robot, task)] and asked == [] and executor.pickups_aborted == 1
    assert executor.tasks[robot] is None and executor.current[robot] is None
    next_evaluation(sim, robot)
    # The same task again (the robot is still far): it is now routing to the bucket, with no second abort.
    assert asked == [robot] and executor.tasks[robot] == task and len(aborted) == 1
    assert isinstance(executor.current[robot], RouteStep)


def test_the_state_is_both_views_with_the_layouts_waypoints():
    sim = short_sim(robots=2)
    state = sim.state
    assert isinstance(state, GreedyState)
    assert state.word_station_waypoint(0) == GRID_NODES + 9 + 1
    assert state.letter_station_waypoint(2) == GRID_NODES + 6 + 1
    assert state.spot_waypoint(0) == 26
    # Every bucket starts on a distinct spot, and the spots left are free.
    spots = [state.storage.stored_spot(b) for b in range(68)]
    assert len(set(spots)) == 68 and None not in spots
    assert sorted(state.storage.free_spots()) == sorted(set(range(84)) - set(spots))
    # No robot has a current waypoint before its first route (section 2.8).
    assert [state.current_waypoint(r) for r in range(2)] == [None, None]
    assert sum(state.robots_at_waypoint(w) for w in range(state.layout.n_waypoints)) == 0


def test_robots_start_clear_of_the_greedy_buckets_and_stations():
    sim = short_sim(robots=60, seed=4)
    robots = np.asarray(sim.fleet.positions)
    buckets = sim.warehouse.bucket_positions
    gaps = np.hypot(*(robots[:, None, :] - buckets[None, :, :]).transpose(2, 0, 1))
    assert gaps.min() > 8.0  # robot radius + bucket radius
    stations = np.array([s.xy for s in sim._all_stations()])
    assert np.hypot(*(robots[:, None, :] - stations[None, :, :]).transpose(2, 0, 1)).min() > 9.0


# ---- whole runs
class GreedyInvariantChecker(InvariantChecker):
    """The simple world's letter, bucket and map invariants, and the greedy world's books and routes."""

    def __init__(self) -> None:
        super().__init__()
        self.arrivals_at_stations = 0

    def storage(self, sim: Simulation) -> None:  # type: ignore[override]
        state = sim.state
        assert isinstance(state, GreedyState)
        books = state.storage
        books.check()
        carriers = np.asarray(sim.fleet.bucket_carriers)
        for bucket in range(sim.spec.world.n_buckets):
            spot = books.stored_spot(bucket)
            if carriers[bucket] < 0:
                # A bucket not carried stands on its spot's waypoint; a carried one stands on none.
                assert spot is not None, f"bucket {bucket} stands outside storage"
                distance = np.hypot(*(sim.fleet.bucket_positions[bucket] - books.position(spot)))
                assert distance < sim.spec.world.tolerance / 3.0 + 1e-9
            else:
                assert spot is None
        current = np.asarray(sim.fleet.current_waypoints)
        counted = np.bincount(current[current >= 0], minlength=state.layout.n_waypoints)
        assert (np.asarray(sim.graph.robot_counts) == counted).all(), "graph counts differ from the robots'"
        for robot, step in enumerate(sim.executor.current):
            if isinstance(step, RouteStep):
                assert sim.fleet.route_destinations[robot] == step.waypoint
            elif isinstance(step, WordTransferStep | BundleTransferStep):
                # A transfer starts only at the end of the route: at rest on the station centre.
                centre = (
                    state.word_station_waypoint(step.station)
                    if isinstance(step, WordTransferStep)
                    else state.letter_station_waypoint(step.station)
                )
                offset = np.hypot(*(sim.fleet.positions[robot] - state.layout.positions[centre]))
                assert offset < sim.spec.world.tolerance / 3.0 + 1e-9
                assert sim.fleet.carrying[robot] >= 0
                self.arrivals_at_stations += 1
            elif isinstance(step, PickupStep):
                assert sim.fleet.carrying[robot] == step.bucket


@pytest.mark.parametrize(
    ("robots", "flags"),
    [(20, ()), (60, ()), (20, ("world.gothru=true",)), (20, ("world.no_interaction=true",))],
    ids=["20", "60", "gothru-20", "no-interaction-20"],
)
def test_conservation_and_routes_at_every_event(robots, flags):
    spec = greedy_spec(f"robots={robots}", "seed=3", "warmup=10", "duration=60", "window=30", *flags)
    sim = Simulation(spec)
    check = GreedyInvariantChecker()
    summary = sim.run(observer=check)
    assert check.calls > robots and check.arrivals_at_stations > 0
    assert summary["letters_placed"] > 0
    assert summary["warmup_seconds"] == pytest.approx(10.0)
    assert sum(summary["letters_timeline"]) == summary["letters_placed"]
    if flags:
        assert summary["collisions"]["robot"] == 0


def test_a_greedy_run_is_deterministic_for_a_seed_and_differs_between_seeds():
    runs = [
        comparable(
            Simulation(
                greedy_spec("robots=20", f"seed={seed}", "warmup=20", "duration=60", "window=30")
            ).run()
        )
        for seed in (1, 1, 2)
    ]
    assert runs[0] == runs[1]
    assert runs[0] != runs[2]
    assert runs[0]["letters_placed"] > 0 and runs[0]["sim_seconds"] == pytest.approx(60.0)


@pytest.mark.parametrize(
    "overrides",
    [
        ("method=repel",),
        ("method=best_evade",),
        ("learner=stateless_q", "actions=paper_base"),
        ("learner=stateless_q", "actions=paper_base", "use_kernel_learner=false", "use_reflexes=false"),
    ],
    ids=["repel", "best-evade", "stateless-q", "stateless-q-python"],
)
def test_coordination_methods_and_learners_run_on_the_greedy_world(overrides):
    spec = greedy_spec("robots=30", "seed=2", "warmup=0", "duration=30", "window=30", *overrides)
    summary = Simulation(spec).run()
    assert summary["conflicts"] > 0
    assert summary["sim_seconds"] == pytest.approx(30.0)


def test_the_python_and_kernel_learners_agree_on_the_greedy_world():
    base = ("robots=30", "seed=2", "warmup=0", "duration=30", "window=30", "learner=stateless_q")
    kernel = Simulation(greedy_spec(*base, "actions=paper_base")).run()
    python = Simulation(greedy_spec(*base, "actions=paper_base", "use_kernel_learner=false")).run()
    assert comparable(kernel, "python_decisions") == comparable(python, "python_decisions")


# ---- refusals
def test_an_unknown_layout_is_refused_by_its_key():
    with pytest.raises(
        ConfigError, match=r"world.layout='grid' is invalid: must be one of storage_grid, waypoints"
    ):
        specs_from_config(composed("world.layout=grid"))


def test_a_greedy_map_that_cannot_route_is_refused_before_the_run():
    # 45 grid rows: the top row is a storage row, which walls spots in (section 2.3).
    with pytest.raises(ConfigError, match=r"world.map_height=593.0 is invalid: .*\(world.layout=waypoints\)"):
        specs_from_config(composed("world=greedy", "world.map_height=593.0"))


def test_the_greedy_world_config_is_the_simple_world_but_for_its_layout():
    simple, greedy = WorldConfig(), greedy_spec().world
    assert dataclasses.replace(greedy, layout="storage_grid") == simple


MOVE_RULE_FIELDS = (
    "arrival_first",
    "commitment_evade_test_only",
    "evade_test_needs_sight",
    "lookahead_floor_radii",
    "horizon_floor",
    "stale_horizon_quirk",
    "scaled_cruise_estimate",
    "evade_renews_commitment",
    "evade_exit_resnaps",
    "walls_alone_make_gap",
)


@pytest.mark.parametrize(("world", "driver"), [("greedy", True), ("alphabet_soup", False)])
def test_the_motion_group_gives_the_kernels_own_driver_rules_or_its_defaults(world, driver):
    (spec,) = specs_from_config(composed(f"world={world}"))
    params = fleet_params(spec.world, spec.motion, dt=None, seed=0)
    expected = _kernel.FleetParams()
    if driver:
        expected.use_driver_rules()
    assert {f: getattr(params, f) for f in MOVE_RULE_FIELDS} == {
        f: getattr(expected, f) for f in MOVE_RULE_FIELDS
    }
    r = spec.world.robot_radius
    assert params.cone_lookahead == pytest.approx((2.3 if driver else 3.0) * r)
    assert params.evade_radius == pytest.approx((2.3 if driver else 3.0) * r)


def radius_commit(a: float, r: float, v: float) -> float:
    """t solves r = v t + a t^2 / 2 (a radius covered from speed v); the driver commits t / 2."""
    return (-v + (v * v + 2 * a * r) ** 0.5) / a / 2


def conflict_commits(*overrides: str) -> list[float]:
    """What each action commits after a conflict, as the kernel is told (reflex durations)."""
    sim = Simulation(greedy_spec("robots=2", "warmup=0", "duration=1", "window=1", *overrides))
    return [action.reflex(_kernel.CONFLICT).duration_s for action in sim.coordinator.actions]


def test_original_commits_for_the_driver_radius_time_in_the_greedy_world():
    t_c = radius_commit(100.0, 4.0, 50.0)
    assert t_c == pytest.approx(0.0372281323269, abs=1e-12)
    assert conflict_commits() == [pytest.approx(t_c, abs=1e-15)]
    assert greedy_spec().method.params.commit_s is None  # left to the world, not copied into the config


def test_the_radius_commitment_follows_the_world_constants():
    assert conflict_commits("world.max_velocity=40", "world.robot_radius=5") == [
        pytest.approx(radius_commit(100.0, 5.0, 40.0), abs=1e-15)
    ]


def test_a_given_commitment_wins_over_the_world_and_the_simple_world_keeps_its_quarter_second():
    assert conflict_commits("method.commit_s=0.5") == [0.5]
    assert conflict_commits("motion.conflict_commit_s=0.1") == [pytest.approx(0.1)]
    (simple,) = specs_from_config(composed("robots=2", "duration=1", "window=1"))
    assert [a.reflex(_kernel.CONFLICT).duration_s for a in Simulation(simple).coordinator.actions] == [0.25]
    assert greedy_spec("method=repel").method.name == "repel"


def test_action_set_members_take_the_world_commitment_too():
    t_c = radius_commit(100.0, 4.0, 50.0)
    commits = conflict_commits(
        "learner=random", "actions.methods=[{name: repel, duration_ms: 200}, {name: original}]"
    )
    assert commits == [pytest.approx(0.2), pytest.approx(t_c, abs=1e-15)]


@pytest.mark.parametrize("value", ["fast", "-0.1", "true", "inf"])
def test_a_bad_world_commitment_is_refused_naming_the_key_and_the_allowed_values(value):
    with pytest.raises(
        ConfigError,
        match=r"motion\.conflict_commit_s=.* is invalid: must be a finite number >= 0 \(seconds\) or 'radius",
    ):
        greedy_spec(f"motion.conflict_commit_s={value}")


def test_the_reference_motion_group_mirrors_the_motion_defaults():
    assert composed()["motion"] == dataclasses.asdict(MotionConfig())


@pytest.mark.parametrize(
    ("override", "message"),
    [
        ("motion.horizon_floor_s=-1", r"motion\.horizon_floor_s=-1 is invalid: must be >= 0"),
        (
            "motion.lookahead_floor_radii=-0.5",
            r"motion\.lookahead_floor_radii=-0\.5 is invalid: must be >= 0",
        ),
        ("motion.arrival_first=1", r"motion\.arrival_first=1 is invalid: must be true or false"),
    ],
)
def test_bad_driver_rules_are_refused_by_their_key(override, message):
    with pytest.raises(ConfigError, match=message):
        specs_from_config(composed("world=greedy", override))


def test_an_explicit_null_commitment_is_the_world_one_and_a_word_is_refused():
    assert conflict_commits("method.commit_s=null") == [
        pytest.approx(radius_commit(100.0, 4.0, 50.0), abs=1e-15)
    ]
    with pytest.raises(ConfigError, match=r"method\.commit_s: expected a number, got 'fast'"):
        greedy_spec("method.commit_s=fast")
