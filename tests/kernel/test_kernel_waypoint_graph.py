"""The WaypointGraph binding: argument checks, errors naming the argument, and live read-only views.

The search itself is tested against hand-computed answers in cpp/tests/test_waypoint_graph.cpp and against
a plain Python reading of its rules in tests/world/test_waypoint_graph.py.
"""

from __future__ import annotations

import gc

import numpy as np
import pytest

from ei_framework._kernel import NO_WAYPOINT, WaypointGraph

# 0 -> 1 -> 2 -> 0 around a triangle, and 0 -> 2 directly; 1 is a storage spot.
POSITIONS = np.array([[0.0, 0.0], [10.0, 0.0], [0.0, 10.0]])
OFFSETS = np.array([0, 2, 3, 4])
TARGETS = np.array([1, 2, 2, 0])
WEIGHTS = np.array([10.0, 10.0, 14.142135623730951, 10.0])
STORAGE = np.array([False, True, False])


def triangle(**kwargs: object) -> WaypointGraph:
    return WaypointGraph(POSITIONS, OFFSETS, TARGETS, WEIGHTS, STORAGE, **kwargs)  # type: ignore[arg-type]


def test_routes_on_a_triangle() -> None:
    graph = triangle()
    assert graph.next_waypoint(0, 2, False) == 2
    assert graph.next_waypoint(0, 1, True) == 1, "a spot is entered as the destination"
    assert graph.next_waypoint(2, 1, False) == 0
    assert graph.next_waypoint(1, 1, False) == 1
    graph.add_robot(2)  # 0 -> 2 now waits behind an estimate of 40, but 2 is the destination: no penalty
    assert graph.next_waypoint(0, 2, False) == 2
    assert triangle(max_expansions=0).next_waypoint(0, 2, False) == NO_WAYPOINT


@pytest.mark.parametrize(
    ("argument", "value", "message"),
    [
        ("positions", [[0.0, 0.0]], "positions must be a numpy float64 array"),
        ("positions", POSITIONS.astype(np.float32), r"positions must be a float64 array of shape \(N, 2\)"),
        ("positions", np.array([[0.0, np.nan]] * 3), "positions must not contain NaN"),
        ("out_offsets", OFFSETS.astype(float), "out_offsets must be an integer array"),
        ("out_offsets", OFFSETS[:3], r"out_offsets must have one entry per waypoint plus one \(4\), got 3"),
        ("out_offsets", OFFSETS.reshape(2, 2), r"out_offsets must be a numpy integer array of shape \(N,\)"),
        ("edge_target", np.array([1, 2, 2, 3]), r"edge_target\[3\] = 3 is not a waypoint index"),
        ("edge_target", np.array([1, 1, 2, 0]), "waypoint 0 has two edges to waypoint 1"),
        ("edge_weight", np.array([10.0, -1.0, 1.0, 1.0]), r"edge_weight\[1\] must be finite and >= 0"),
        ("is_storage", STORAGE.astype(np.int8), "is_storage must be a bool array"),
        ("is_storage", STORAGE[:2], r"is_storage must have one entry per waypoint \(3\), got 2"),
    ],
)
def test_bad_arrays_name_the_argument(argument: str, value: object, message: str) -> None:
    arrays = dict(
        positions=POSITIONS, out_offsets=OFFSETS, edge_target=TARGETS, edge_weight=WEIGHTS, is_storage=STORAGE
    )
    arrays[argument] = value  # type: ignore[assignment]
    with pytest.raises(ValueError, match=message):
        WaypointGraph(**arrays)  # type: ignore[arg-type]


def test_bad_parameters_and_indices() -> None:
    with pytest.raises(ValueError, match="crowding_penalty must be finite and >= 0"):
        triangle(crowding_penalty=-1.0)
    with pytest.raises(ValueError, match="max_expansions must be >= 0"):
        triangle(max_expansions=-1)
    graph = triangle()
    with pytest.raises(ValueError, match=r"current = 3 is not a waypoint index in \[0, 3\)"):
        graph.next_waypoint(3, 0, False)
    with pytest.raises(ValueError, match="destination = -1"):
        graph.next_waypoint(0, -1, False)
    with pytest.raises(ValueError, match="has no robot to remove"):
        graph.remove_robot(0)
    with pytest.raises(ValueError, match="must be >= 0"):
        graph.set_robot_count(0, -2)
    with pytest.raises(ValueError, match="finite"):
        graph.nearest(float("inf"), 0.0)


def test_inputs_are_copied() -> None:
    positions, weights = POSITIONS.copy(), WEIGHTS.copy()
    graph = WaypointGraph(positions, OFFSETS, TARGETS, weights, STORAGE)
    positions[:] = 100.0
    weights[1] = 1e6
    assert graph.nearest(9.0, 1.0) == 1
    assert graph.next_waypoint(0, 2, False) == 2


def test_views_are_read_only_live_and_keep_the_graph_alive() -> None:
    graph = triangle(seed=4)
    counts = graph.robot_counts
    assert counts.dtype == np.int32 and counts.shape == (3,)
    graph.add_robot(1)
    graph.add_robot(1)
    graph.set_robot_count(2, 5)
    assert counts.tolist() == [0, 2, 5], "a view, not a copy"
    with pytest.raises(ValueError, match="read-only"):
        counts[0] = 1
    priority = graph.tie_priority
    assert sorted(priority.tolist()) == [0, 1, 2]
    assert priority.tolist() == triangle(seed=4).tie_priority.tolist()
    del graph
    gc.collect()
    assert counts.tolist() == [0, 2, 5]
    assert (triangle().waypoint_count, triangle().edge_count, triangle(seed=9).seed) == (3, 4, 9)
