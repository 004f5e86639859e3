"""Route following through the bindings: Fleet.route_to over a WaypointGraph with the driver's rules.

The rules themselves are tested scene by scene in cpp/tests/test_waypoint_routes.cpp; here: the Python
surface (the rule fields and use_driver_rules, the current-waypoint and destination views, the graph's live
counts, errors naming what is wrong), and a lone robot routed across the default greedy layout, which must
step only along the layout's edges, stop at every waypoint and raise ARRIVED once, at its destination.
"""

from __future__ import annotations

import gc
import itertools

import numpy as np
import pytest

from ei_framework import _kernel as k
from ei_framework.world.config import WorldConfig
from ei_framework.world.waypoint_graph import waypoint_graph
from ei_framework.world.waypoint_layout import WaypointLayout

R = 4.0
DT = 1.0 / 60.0

# A (50, 150) -> B (100, 150) -> C (100, 200) -> A, with lengths as weights.
POSITIONS = np.array([[50.0, 150.0], [100.0, 150.0], [100.0, 200.0]])
OFFSETS = np.array([0, 1, 2, 3])
TARGETS = np.array([1, 2, 0])
WEIGHTS = np.array([50.0, 50.0, np.hypot(50.0, 50.0)])
STORAGE = np.array([False, False, False])


def driver_params() -> k.FleetParams:
    params = k.FleetParams()
    params.use_driver_rules()
    params.cone_lookahead = 2.3 * R
    params.evade_radius = 2.3 * R
    params.evade_wait_probability = 0.9
    params.evade_exit_probability = 0.75
    return params


def fleet(params: k.FleetParams, robots: list[tuple[float, float]]) -> k.Fleet:
    rc = np.array(robots, dtype=float)
    return k.Fleet(params, k.Discs(rc, np.full(len(rc), R)), k.Discs(np.zeros((0, 2)), np.zeros(0)))


def test_defaults_are_the_simple_world_and_use_driver_rules_sets_the_driver() -> None:
    params = k.FleetParams()
    assert not params.arrival_first and not params.commitment_evade_test_only
    assert not params.evade_test_needs_sight and not params.stale_horizon_quirk
    assert not params.scaled_cruise_estimate and not params.evade_renews_commitment
    assert not params.evade_exit_resnaps and not params.walls_alone_make_gap
    assert params.lookahead_floor_radii == 3.0 and params.horizon_floor == 0.001
    params.use_driver_rules()
    assert params.arrival_first and params.commitment_evade_test_only and params.evade_test_needs_sight
    assert params.stale_horizon_quirk and params.scaled_cruise_estimate and params.evade_renews_commitment
    assert params.evade_exit_resnaps and params.walls_alone_make_gap
    assert params.lookahead_floor_radii == pytest.approx(2.3) and params.horizon_floor == 0.05


def test_bad_rule_values_are_refused() -> None:
    for field in ("lookahead_floor_radii", "horizon_floor"):
        params = k.FleetParams()
        setattr(params, field, -1.0)
        with pytest.raises(ValueError, match=field):
            fleet(params, [(50.0, 50.0)])


def test_a_route_over_three_waypoints_arrives_once_and_the_counts_follow() -> None:
    graph = k.WaypointGraph(POSITIONS, OFFSETS, TARGETS, WEIGHTS, STORAGE)
    f = fleet(driver_params(), [(52.0, 151.0)])  # off A: it drives to A before routing on
    f.set_waypoint_graph(graph, POSITIONS)
    f.route_to(0, 2)
    assert f.task_kinds[0] == k.TASK_ROUTE_TO and f.route_destinations[0] == 2
    taken = [int(f.current_waypoints[0])]
    arrivals = 0
    while f.time < 20.0:
        event = f.advance(f.time + DT)
        current = int(f.current_waypoints[0])
        if current != taken[-1]:
            taken.append(current)
            assert np.hypot(*f.velocities[0]) == 0.0, "the robot stands at a waypoint when it routes on"
        assert list(graph.robot_counts) == [int(w == current) for w in range(3)]
        if event is not None:
            assert event[2] == k.ARRIVED
            arrivals += 1
            break
    assert taken == [-1, 0, 1, 2]
    assert arrivals == 1
    assert np.hypot(*(f.positions[0] - POSITIONS[2])) < f.params.arrival_tolerance
    assert f.task_kinds[0] == k.TASK_IDLE and f.route_destinations[0] == -1
    with pytest.raises(ValueError, match="read-only"):
        f.current_waypoints[0] = 1
    f.move_to(0, 20.0, 20.0)
    assert f.current_waypoints[0] == -1 and list(graph.robot_counts) == [0, 0, 0]


def test_errors_name_what_is_wrong() -> None:
    graph = k.WaypointGraph(POSITIONS, OFFSETS, TARGETS, WEIGHTS, STORAGE)
    f = fleet(driver_params(), [(50.0, 150.0)])
    with pytest.raises(ValueError, match="route_to needs a waypoint graph"):
        f.route_to(0, 1)
    with pytest.raises(ValueError, match="positions"):
        f.set_waypoint_graph(graph)
    with pytest.raises(ValueError, match="one row per waypoint"):
        f.set_waypoint_graph(graph, POSITIONS[:2])
    f.set_waypoint_graph(graph, POSITIONS)
    with pytest.raises(ValueError, match=r"destination 3 out of range \[0, 3\)"):
        f.route_to(0, 3)
    f.route_to(0, 1)
    with pytest.raises(ValueError, match="robot 0 has a route_to command"):
        f.set_waypoint_graph(None)
    f.idle(0)
    f.set_waypoint_graph(None)
    assert f.current_waypoints[0] == -1


def test_the_fleet_keeps_its_graph_alive() -> None:
    f = fleet(driver_params(), [(50.0, 150.0)])
    f.set_waypoint_graph(k.WaypointGraph(POSITIONS, OFFSETS, TARGETS, WEIGHTS, STORAGE), POSITIONS.copy())
    gc.collect()
    f.route_to(0, 2)
    while f.advance(f.time + DT) is None and f.time < 20.0:
        pass
    assert f.current_waypoints[0] == 2


def test_a_robot_crosses_the_default_layout_along_its_edges() -> None:
    layout = WaypointLayout.from_config(WorldConfig())
    graph = waypoint_graph(layout, R, seed=3)
    params = driver_params()
    params.width, params.height = 200.0, 300.0
    start = layout.positions[layout.grid_node(1, 3)] + np.array([1.0, 0.5])  # an aisle, near a grid node
    f = fleet(params, [tuple(start)])
    f.set_waypoint_graph(graph, layout.positions)
    destination = int(layout.word_queues[3, 1])  # a word station's centre, across the map
    f.route_to(0, destination)
    taken: list[int] = []
    arrived = False
    while f.time < 120.0 and not arrived:
        event = f.advance(f.time + DT)
        current = int(f.current_waypoints[0])
        if not taken or current != taken[-1]:
            if taken:
                assert np.hypot(*f.velocities[0]) == 0.0
                gap = np.hypot(*(f.positions[0] - layout.positions[taken[-1]]))
                assert gap < params.arrival_tolerance, f"left waypoint {taken[-1]} {gap:.3f} away"
            taken.append(current)
        arrived = event is not None and event[2] == k.ARRIVED
    assert arrived
    assert taken[0] == layout.grid_node(1, 3), "snapped to the nearest waypoint"
    assert taken[-1] == destination
    for a, b in itertools.pairwise(taken):
        assert b in layout.out_neighbours(a), f"{a} -> {b} is no edge"
    # The route passes the station's approach point, the only way in (docs/greedy-world.md section 2.5).
    assert int(layout.word_queues[3, 0]) in taken
    assert int(graph.robot_counts.sum()) == 1 and graph.robot_counts[destination] == 1
