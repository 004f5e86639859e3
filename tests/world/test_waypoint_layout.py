"""The greedy world's waypoint graph against the numbers and tables of docs/greedy-world.md sections 2.1-2.6.

Expected values are the page's (read from the Java builder's dump); connectivity is checked with scipy, not
with the module's own search.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import connected_components

from ei_framework.world.config import WorldConfig
from ei_framework.world.layout import scaled
from ei_framework.world.waypoint_layout import WaypointKind, WaypointLayout, nearest, reachable

# Section 2.4, rows top to bottom; '#' and 'o' are storage spots (with or without a bucket at the start).
MAP = """\
21 283.5     . . . . . . . . . . . .               east
20 270.5     . . . . . . . . . . . .               west
19 257.5     . . # # o . # # # # . .               both ways
18 244.5     . . # o # . o # # # . .               both ways
17 231.5     . . . . . . . . . . . .               east
16 218.5     . . # # # . # o o o . .               both ways
15 205.5     . . # # # . # # # o . .               both ways
14 192.5     . . . . . . . . . . . .               west
13 179.5     . . # # # . # # # o . .               both ways
12 166.5     . . # o # . o # # # . .               both ways
11 153.5     . . . . . . . . . . . .               east
10 140.5     . . . . . . . . . . . .               west
 9 127.5     . . # # # . # # # # . .               both ways
 8 114.5     . . # # # . # # # # . .               both ways
 7 101.5     . . . . . . . . . . . .               east
 6  88.5     . . # # # . # o # # . .               both ways
 5  75.5     . . # o # . o # o # . .               both ways
 4  62.5     . . . . . . . . . . . .               west
 3  49.5     . . # # # . # # # # . .               both ways
 2  36.5     . . o # # . # # # o . .               both ways
 1  23.5     . . . . . . . . . . . .               east
 0  10.5     . . . . . . . . . . . .               west
"""
COLUMN_RULE = "^ v . . . ^ . . . . ^ v"

# Section 2.5: station y -> (y of the grid node entering its approach, y of the node its exit leads to).
LETTER_JOINS = {75: (62.5, 88.5), 150: (140.5, 166.5), 225: (218.5, 231.5)}
WORD_JOINS = {
    37.5: (49.5, 23.5),
    75: (88.5, 62.5),
    112.5: (127.5, 101.5),
    150: (166.5, 140.5),
    187.5: (205.5, 179.5),
    225: (231.5, 218.5),
    262.5: (270.5, 244.5),
}


@pytest.fixture(scope="module")
def layout() -> WaypointLayout:
    return WaypointLayout.from_config(WorldConfig())


def edge_set(layout: WaypointLayout) -> set[tuple[int, int]]:
    return set(zip(layout.edge_source.tolist(), layout.edge_target.tolist(), strict=True))


def index_at(layout: WaypointLayout, x: float, y: float) -> int:
    hits = np.flatnonzero(np.all(np.isclose(layout.positions, [x, y]), axis=1))
    assert len(hits) == 1, (x, y)
    return int(hits[0])


def strongly_connected(layout: WaypointLayout, keep: np.ndarray) -> bool:
    nodes = np.flatnonzero(keep)
    sub = {int(w): k for k, w in enumerate(nodes)}
    pairs = [(sub[a], sub[b]) for a, b in edge_set(layout) if a in sub and b in sub]
    rows, cols = zip(*pairs, strict=True)
    matrix = csr_matrix((np.ones(len(pairs)), (rows, cols)), shape=(len(nodes), len(nodes)))
    return connected_components(matrix, directed=True, connection="strong")[0] == 1


def direction_of(layout: WaypointLayout, a: int, b: int, edges: set[tuple[int, int]]) -> str:
    forward, backward = (a, b) in edges, (b, a) in edges
    return {(True, True): "both", (True, False): "forward", (False, True): "backward"}[(forward, backward)]


def test_the_default_graph_has_the_counts_of_section_2_6(layout):
    edges = edge_set(layout)
    assert (layout.grid.columns, layout.grid.rows) == (12, 22)
    assert layout.n_waypoints == 294
    assert np.count_nonzero(np.isin(layout.kind, [WaypointKind.AISLE, WaypointKind.SPOT])) == 264
    assert np.count_nonzero(layout.letter_station >= 0) + np.count_nonzero(layout.word_station >= 0) == 30
    assert layout.n_edges == len(edges) == 813  # no (from, to) pair twice
    assert sum((b, a) in edges for a, b in edges) == 558
    assert len(layout.spots) == np.count_nonzero(layout.is_spot) == 84


def test_grid_nodes_are_13_apart_from_27_5_10_5_row_by_row(layout):
    grid = layout.positions[:264]
    assert np.array_equal(np.unique(grid[:, 0]), 27.5 + 13 * np.arange(12))
    assert np.array_equal(np.unique(grid[:, 1]), 10.5 + 13 * np.arange(22))
    assert (grid[:, 0].max(), grid[:, 1].max()) == (170.5, 283.5)
    for i, j in [(0, 0), (0, 11), (5, 3), (21, 11)]:
        assert tuple(layout.positions[layout.grid_node(i, j)]) == (27.5 + 13 * j, 10.5 + 13 * i)


def test_storage_spots_are_the_rows_and_columns_of_section_2_3(layout):
    spots = layout.positions[layout.spots]
    assert np.array_equal(np.unique(spots[:, 0]), [53.5, 66.5, 79.5, 105.5, 118.5, 131.5, 144.5])
    rows = [2, 3, 5, 6, 8, 9, 12, 13, 15, 16, 18, 19]
    assert np.array_equal(np.unique(spots[:, 1]), 10.5 + 13 * np.array(rows))
    expected = {(i, j) for i in rows for j in [2, 3, 4, 6, 7, 8, 9]}
    found = {(int(w) // 12, int(w) % 12) for w in layout.spots}
    assert found == expected


def test_the_ascii_map_of_section_2_4_is_the_spot_mask(layout):
    for line in MAP.splitlines():
        row, y, *cells = line.split()[:14]
        row, y = int(row), float(y)
        assert len(cells) == 12
        for j, cell in enumerate(cells):
            w = index_at(layout, 27.5 + 13 * j, y)
            assert w == layout.grid_node(row, j)
            assert layout.is_spot[w] == (cell in "#o"), (row, j)


def test_every_row_and_column_has_the_direction_of_the_tables(layout):
    edges = edge_set(layout)
    row_rule = {"east": "forward", "west": "backward", "both ways": "both"}
    for line in MAP.splitlines():
        row, rule = int(line.split()[0]), " ".join(line.split()[14:])
        found = {direction_of(layout, layout.grid_node(row, j - 1), layout.grid_node(row, j), edges)
                 for j in range(1, 12)}  # fmt: skip
        assert found == {row_rule[rule]}, row
    column_rule = {"^": "forward", "v": "backward", ".": "both"}
    for j, mark in enumerate(COLUMN_RULE.split(" ")):
        found = {direction_of(layout, layout.grid_node(i - 1, j), layout.grid_node(i, j), edges)
                 for i in range(1, 22)}  # fmt: skip
        assert found == {column_rule[mark]}, j
    assert COLUMN_RULE.split(" ") == [{1: "^", -1: "v", 0: "."}[d] for d in layout.grid.column_directions()]


def test_grid_edges_join_4_neighbours_only_and_weigh_their_length(layout):
    source, target = layout.edge_source, layout.edge_target
    grid = (source < 264) & (target < 264)
    assert np.count_nonzero(grid) == 813 - 40
    assert np.allclose(layout.edge_weight[grid], 13)
    lengths = np.hypot(*(layout.positions[target] - layout.positions[source]).T)
    assert np.allclose(layout.edge_weight, lengths)
    assert np.all(np.diff(layout.out_offsets) >= 0) and layout.out_offsets[-1] == 813


def check_queue(layout, queue, station_xy, along_y, entered_from, leaves_to, edges):
    approach, centre, exit_ = (int(w) for w in queue)
    sx, sy = station_xy
    assert tuple(layout.positions[centre]) == (sx, sy)
    assert tuple(layout.positions[approach]) == (sx, sy - 12.5 * along_y)
    assert tuple(layout.positions[exit_]) == (sx, sy + 12.5 * along_y)
    assert [layout.kind[w] for w in queue] == [WaypointKind.APPROACH, WaypointKind.CENTRE, WaypointKind.EXIT]
    into = [(a, b) for a, b in edges if b in queue and a not in queue]
    out_of = [(a, b) for a, b in edges if a in queue and b not in queue]
    inside = [(a, b) for a, b in edges if a in queue and b in queue]
    assert sorted(inside) == [(approach, centre), (centre, exit_)]
    assert into == [(entered_from, approach)]
    assert out_of == [(exit_, leaves_to)]
    for a, b in [*into, *out_of, *inside]:
        k = next(k for k in range(layout.n_edges) if (layout.edge_source[k], layout.edge_target[k]) == (a, b))
        assert math.isclose(layout.edge_weight[k], math.dist(layout.positions[a], layout.positions[b]))
        assert 12.5 - 1e-9 <= layout.edge_weight[k] <= 25.23


def test_letter_station_queues_pass_towards_plus_y_joined_to_column_0(layout):
    edges = edge_set(layout)
    assert len(layout.letter_queues) == 3
    for k, (y, (y_in, y_out)) in enumerate(LETTER_JOINS.items()):
        queue = layout.letter_queues[k]
        entered, left = index_at(layout, 27.5, y_in), index_at(layout, 27.5, y_out)
        check_queue(layout, queue, (5, y), +1, entered, left, edges)
        assert list(layout.letter_joins[k]) == [entered, left]
        assert (
            list(layout.letter_station[queue]) == [k, k, k] and list(layout.word_station[queue]) == [-1] * 3
        )


def test_word_station_queues_pass_towards_minus_y_joined_to_the_last_column(layout):
    edges = edge_set(layout)
    assert len(layout.word_queues) == 7
    for k, (y, (y_in, y_out)) in enumerate(WORD_JOINS.items()):
        queue = layout.word_queues[k]
        entered, left = index_at(layout, 170.5, y_in), index_at(layout, 170.5, y_out)
        check_queue(layout, queue, (195, y), -1, entered, left, edges)
        assert list(layout.word_joins[k]) == [entered, left]
        assert (
            list(layout.word_station[queue]) == [k, k, k] and list(layout.letter_station[queue]) == [-1] * 3
        )


def test_the_graph_is_strongly_connected_with_and_without_storage_spots(layout):
    assert strongly_connected(layout, np.ones(294, dtype=bool))
    assert strongly_connected(layout, ~layout.is_spot)
    assert layout.reachable(0).all() and layout.reachable(0, backwards=True).all()
    aisles = ~layout.is_spot
    assert np.array_equal(layout.reachable(0, aisles), aisles)


def test_reachable_does_not_enter_forbidden_nodes_and_follows_direction():
    sources, targets = np.array([0, 1, 2, 3]), np.array([1, 2, 3, 0])  # a one-way ring 0 -> 1 -> 2 -> 3 -> 0
    assert reachable(4, sources, targets, 0).all()
    assert list(reachable(4, sources, targets, 0, np.array([True, True, False, True]))) == [1, 1, 0, 0]
    assert list(reachable(4, sources[:2], targets[:2], 1)) == [0, 1, 1, 0]


def test_nearest_is_the_first_strictly_nearer_in_waypoint_order(layout):
    def scan(point):
        best, best_distance = None, math.inf
        for w, xy in enumerate(layout.positions):
            if math.dist(xy, point) < best_distance:
                best, best_distance = w, math.dist(xy, point)
        return best

    rng = np.random.default_rng(5)
    for point in rng.uniform([0, 0], [200, 300], size=(200, 2)):
        assert layout.nearest_waypoint(point) == scan(point)
    assert layout.nearest_waypoint((34.0, 10.5)) == 0  # halfway between nodes 0 and 1
    assert layout.nearest_waypoint((5, 150)) == layout.letter_queues[1, 1]
    assert nearest(np.array([[1.0, 0.0], [-1.0, 0.0]]), (0, 0)) == 0


def expected_counts(config: WorldConfig) -> dict[str, int]:
    """Sections 2.2-2.4's formulas, counted from the rules rather than from the module's arrays."""
    spacing = 2 * config.bucket_radius + 2 * config.tolerance
    nx = math.floor((config.map_width - 2 * config.station_radius - 8 * config.robot_radius) / spacing)
    ny = math.floor((config.map_height - 2 * config.robot_radius) / spacing)
    storage_rows = [i for i in range(ny) if i % 10 in (2, 3, 5, 6, 8, 9)]
    storage_columns = [j for j in range(2, nx - 2) if j % 5 != 0]
    two_way_columns = [j for j in range(2, nx - 2) if j % 10 not in (0, 5)]
    horizontal = (nx - 1) * (ny + len(storage_rows))
    vertical = (ny - 1) * (nx + len(two_way_columns))
    stations = config.n_letter_stations + config.n_word_stations
    return {
        "columns": nx,
        "rows": ny,
        "waypoints": nx * ny + 3 * stations,
        "spots": len(storage_rows) * len(storage_columns),
        "edges": horizontal + vertical + 4 * stations,
    }


@pytest.mark.parametrize(
    "config",
    [
        WorldConfig(),
        # 18 x 32: a second block of columns, with the -y cross aisle at column 10.
        scaled(WorldConfig(), 2),
        # 26 x 42: column 25 (j mod 10 = 5) is the last column, whose rule wins.
        WorldConfig(map_width=386, map_height=560, n_word_stations=12),
        WorldConfig(robot_radius=6, bucket_radius=3, tolerance=3, map_height=280, n_buckets=50),
    ],
    ids=["default", "scaled-2", "386x560", "other-radii"],
)
def test_larger_maps_repeat_the_pattern(config):
    layout = WaypointLayout.from_config(config)
    expected = expected_counts(config)
    found = {
        "columns": layout.grid.columns,
        "rows": layout.grid.rows,
        "waypoints": layout.n_waypoints,
        "spots": len(layout.spots),
        "edges": layout.n_edges,
    }
    assert found == expected
    nx, ny = expected["columns"], expected["rows"]
    edges = edge_set(layout)
    aisle_rows = {i for i in range(ny) if i % 10 in (0, 1, 4, 7)}
    for w in layout.spots.tolist():
        row = w // nx
        aisle_neighbours = [w + d * nx for d in (-1, 1) if row + d in aisle_rows]
        assert any((w, v) in edges and (v, w) in edges for v in aisle_neighbours), w
    for i in range(ny):
        rule = "backward" if i % 10 in (0, 4) else "forward" if i % 10 in (1, 7) else "both"
        found = {direction_of(layout, i * nx + j - 1, i * nx + j, edges) for j in range(1, nx)}
        assert found == {rule}, i
    for j in range(nx):
        # The edge columns come first: in the 386 x 560 map column 25 (j mod 10 = 5) is the last one.
        edge_rule = {0: "forward", 1: "backward", nx - 2: "forward", nx - 1: "backward"}
        rule = edge_rule.get(j, {5: "forward", 0: "backward"}.get(j % 10, "both"))
        found = {direction_of(layout, (i - 1) * nx + j, i * nx + j, edges) for i in range(1, ny)}
        assert found == {rule}, j
    assert strongly_connected(layout, np.ones(layout.n_waypoints, dtype=bool))
    assert strongly_connected(layout, ~layout.is_spot)


def test_each_length_comes_from_its_own_radius():
    # Robot radius 6 > station radius 5: the stations move in to x = 6 and the margins follow the robot.
    config = WorldConfig(robot_radius=6, bucket_radius=3, tolerance=3, map_height=280, n_buckets=50)
    layout = WaypointLayout.from_config(config)
    assert (layout.grid.columns, layout.grid.rows, layout.grid.spacing) == (11, 22, 12)  # 142 / 12, 268 / 12
    assert tuple(layout.positions[0]) == (35, 12)  # (200 - 142 + 12) / 2, (280 - 268 + 12) / 2
    assert tuple(layout.positions[layout.letter_queues[0, 1]]) == (6, 70)
    assert tuple(layout.positions[layout.word_queues[0, 1]]) == (194, 35)
    assert tuple(layout.positions[layout.word_queues[0, 0]]) == (194, 47.5)


@pytest.mark.parametrize(
    ("config", "key"),
    [
        (WorldConfig(map_width=100, n_buckets=1), "map_width"),  # 4 grid columns
        (WorldConfig(map_height=40, n_buckets=1), "map_height"),  # 2 grid rows
        (scaled(WorldConfig(), 4), "map_height"),  # 45 rows: the top row is westbound, its corner a dead end
        (WorldConfig(map_height=300 + 5 * 13), "map_height"),  # 27 rows: spots on the top row are walled in
        (WorldConfig(n_buckets=85), "n_buckets"),
    ],
    ids=["narrow", "low", "scaled-4", "27-rows", "too-many-buckets"],
)
def test_bad_maps_are_refused_by_their_key(config, key):
    with pytest.raises(ValueError, match=f"^{key}="):
        WaypointLayout.from_config(config)


def test_initial_buckets_take_distinct_spots_drawn_by_the_seed(layout):
    first = layout.initial_bucket_spots(68, np.random.default_rng(1))
    again = layout.initial_bucket_spots(68, np.random.default_rng(1))
    other = layout.initial_bucket_spots(68, np.random.default_rng(2))
    assert np.array_equal(first, again) and not np.array_equal(first, other)
    assert len(set(first.tolist())) == 68 and set(first.tolist()) <= set(layout.spots.tolist())
    with pytest.raises(ValueError, match=r"^n_buckets="):
        layout.initial_bucket_spots(85, np.random.default_rng(1))


def test_the_arrays_are_read_only(layout):
    with pytest.raises(ValueError):
        layout.positions[0, 0] = 1.0
    with pytest.raises(ValueError):
        layout.edge_weight[0] = 1.0
