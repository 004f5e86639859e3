"""The kernel's route search on the default greedy layout against a plain re-reading of section 4.

``reference_next_waypoint`` below is deliberately simple: dictionaries for the open and closed sets and a
full scan of the open set per expansion, as the reference does, with the kernel's tie priority standing in
for the reference's hash order and numpy float32 for its single-precision sums. Random cases (start,
destination, load, crowding, expansion cap) must give the kernel's answer; following the kernel's answers
from every waypoint must reach every destination of the (strongly connected) default graph.
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt
import pytest

from ei_framework._kernel import NO_WAYPOINT, WaypointGraph
from ei_framework.world.config import WorldConfig
from ei_framework.world.waypoint_graph import waypoint_graph
from ei_framework.world.waypoint_layout import WaypointLayout

F32 = np.float32


@pytest.fixture(scope="module")
def layout() -> WaypointLayout:
    return WaypointLayout.from_config(WorldConfig())


def reference_next_waypoint(
    layout: WaypointLayout,
    counts: npt.NDArray[np.int32],
    priority: npt.NDArray[np.int32],
    current: int,
    destination: int,
    carrying: bool,
    penalty: float = 40.0,
    max_expansions: int = 1000,
    stats: dict[str, int] | None = None,
) -> int:
    """Section 4 of docs/greedy-world.md, read literally; -1 for no step."""
    if current == destination:
        return current
    xy = layout.positions.astype(np.float32)

    def estimate(w: int) -> np.float32:
        dx, dy = xy[w, 0] - xy[destination, 0], xy[w, 1] - xy[destination, 1]
        return np.sqrt(dx * dx + dy * dy)

    start = (F32(0), estimate(current), None)
    open_nodes: dict[int, tuple[np.float32, np.float32, int | None]] = {current: start}
    closed: dict[int, int | None] = {}  # node -> parent
    expansions = 0
    while open_nodes:
        best, lowest = -1, F32(math.inf)
        for w, (g, h, _) in open_nodes.items():
            total = g + h
            if total < lowest or (total == lowest and priority[w] < priority[best]):
                best, lowest = w, total
        g, _, parent = open_nodes.pop(best)
        if best == destination or expansions == max_expansions:
            if parent is None:
                return -1
            step = best
            while closed[parent] is not None:
                step, parent = parent, closed[parent]
            return step
        expansions += 1
        closed[best] = parent
        edges = range(layout.out_offsets[best], layout.out_offsets[best + 1])
        for m, weight in zip(layout.edge_target[edges], layout.edge_weight[edges], strict=True):
            m = int(m)
            if m in closed or (carrying and layout.is_spot[m] and m != destination):
                continue
            crowding = F32(0) if m == destination else F32(penalty) * F32(counts[m])
            cost = g + F32(weight)
            if m not in open_nodes:
                open_nodes[m] = (cost, estimate(m) + crowding, best)
            elif open_nodes[m][0] + open_nodes[m][1] > cost:
                if stats is not None and cost > open_nodes[m][0]:
                    stats["longer_replacements"] += 1
                open_nodes[m] = (cost, estimate(m) + crowding, best)
    return -1


def test_hand_computed_detours_on_the_default_layout(layout: WaypointLayout) -> None:
    # From grid node (0, 3) to (0, 0) along the westbound row 0: 3 edges of 13 through (0, 2), which starts at
    # total 13 + 26 = 39. The empty robot's way round (1, 3), the spots (2, 3), (2, 2), then (2, 1) up to
    # (0, 1), is 7 edges (91) with every total on it below 105. A loaded robot must go round the storage block
    # by row 4, at least 15 edges (195).
    graph = waypoint_graph(layout, robot_radius=4.0, seed=0)
    priority = np.array(graph.tie_priority)
    start, goal = layout.grid_node(0, 3), layout.grid_node(0, 0)
    straight, round_ = layout.grid_node(0, 2), layout.grid_node(1, 3)
    for robots, empty, loaded in ((0, straight, straight), (1, straight, straight), (2, round_, straight)):
        # One robot on (0, 2) delays it to 79 (below the way round), two to 119 (above 91, below 195).
        graph.set_robot_count(straight, robots)
        counts = np.array(graph.robot_counts)
        assert graph.next_waypoint(start, goal, False) == empty, f"{robots} robots, empty"
        assert graph.next_waypoint(start, goal, True) == loaded, f"{robots} robots, loaded"
        assert reference_next_waypoint(layout, counts, priority, start, goal, False) == empty
        assert reference_next_waypoint(layout, counts, priority, start, goal, True) == loaded


@pytest.mark.parametrize("seed", [0, 1])
def test_kernel_search_matches_the_reference_reading(layout: WaypointLayout, seed: int) -> None:
    rng = np.random.default_rng(1000 + seed)
    graph = waypoint_graph(layout, robot_radius=4.0, seed=seed)
    capped = waypoint_graph(layout, robot_radius=4.0, seed=seed, max_expansions=30)
    priority = np.array(graph.tie_priority)
    assert np.array_equal(priority, capped.tie_priority)
    stats = {"longer_replacements": 0}
    n, cases, detours, cut_short = layout.n_waypoints, 150, 0, 0
    for case in range(cases):
        robots = int(rng.choice([0, 5, 20, 60, 150]))
        counts = np.bincount(rng.integers(0, n, robots), minlength=n).astype(np.int32)
        for g in (graph, capped):
            g.clear_robot_counts()
            for w in np.flatnonzero(counts):
                g.set_robot_count(int(w), int(counts[w]))
        assert np.array_equal(graph.robot_counts, counts)
        current, destination = (int(w) for w in rng.integers(0, n, 2))
        carrying = bool(rng.random() < 0.5)
        expected = reference_next_waypoint(
            layout, counts, priority, current, destination, carrying, stats=stats
        )
        got = graph.next_waypoint(current, destination, carrying)
        assert got == expected, f"case {case}: {current} -> {destination}, carrying={carrying}"
        uncrowded = reference_next_waypoint(
            layout, np.zeros_like(counts), priority, current, destination, carrying
        )
        detours += expected != uncrowded
        capped_expected = reference_next_waypoint(
            layout, counts, priority, current, destination, carrying, max_expansions=30
        )
        assert capped.next_waypoint(current, destination, carrying) == capped_expected, f"capped case {case}"
        cut_short += capped_expected != expected
    # The cases exercise what makes the search unusual: crowding changes routes, the replacement test swaps
    # in longer paths (a few per search), and the cap changes answers.
    assert detours > 5
    assert stats["longer_replacements"] > cases
    assert cut_short > 5


@pytest.mark.parametrize("carrying", [False, True])
def test_following_next_waypoint_reaches_every_destination(layout: WaypointLayout, carrying: bool) -> None:
    graph = waypoint_graph(layout, robot_radius=4.0, seed=3)
    n = layout.n_waypoints
    heads = {w: set(layout.out_neighbours(w).tolist()) for w in range(n)}
    for destination in range(n):
        # Without crowding an answer depends only on (waypoint, destination), so one per waypoint describes
        # every walk towards this destination.
        step = [graph.next_waypoint(w, destination, carrying) for w in range(n)]
        for w in range(n):
            if w != destination:
                assert step[w] in heads[w], f"{w} -> {destination}: {step[w]} is not an out-neighbour"
            if carrying and step[w] != destination:
                assert not layout.is_spot[step[w]], f"{w} -> {destination}: a loaded robot enters a spot"
        for start in range(n):
            w, steps = start, 0
            while w != destination:
                w, steps = step[w], steps + 1
                assert steps < n, f"the walk from {start} to {destination} loops"


def test_waypoint_graph_takes_the_layout_as_it_is(layout: WaypointLayout) -> None:
    graph = waypoint_graph(layout, robot_radius=4.0, seed=0)
    assert isinstance(graph, WaypointGraph)
    assert (graph.waypoint_count, graph.edge_count) == (294, 813)
    assert graph.crowding_penalty == 40.0 and graph.max_expansions == 1000
    assert [graph.is_storage(w) for w in range(294)] == layout.is_spot.tolist()
    points = np.random.default_rng(5).uniform((0, 0), (200, 300), (200, 2))
    assert [graph.nearest(x, y) for x, y in points] == [layout.nearest_waypoint(p) for p in points]
    assert waypoint_graph(layout, robot_radius=2.5, seed=0).crowding_penalty == 25.0
    assert graph.next_waypoint(0, 0, False) == 0
    assert NO_WAYPOINT == -1
