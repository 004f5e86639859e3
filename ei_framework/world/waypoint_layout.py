"""The greedy world's compact layout: a waypoint grid, its storage spots, one-way aisles and station queues.

In the reference's second world (``docs/greedy-world.md`` sections 2-3) robots drive from waypoint to
waypoint along directed edges instead of moving freely, and buckets are stored only on grid nodes marked as
storage spots. Everything here is fixed once the world config is known, so it is computed once, as plain
arrays: the route planner and the nearest-waypoint query (to be moved into the kernel) take them as they
are, and the allocator reads the spots and the station waypoints.

Waypoint order: the grid nodes row by row (node ``(i, j)``, row i along y, column j along x, has index
``i * columns + j``), then per letter station its approach, centre and exit, then the same per word
station. The order decides ties of the nearest-waypoint query, which the reference breaks in a hash order
that changes between JVM runs and cannot be matched.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass
from enum import IntEnum

import numpy as np
import numpy.typing as npt

from ei_framework.world.config import WorldConfig

FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.int64]
BoolArray = npt.NDArray[np.bool_]

MARGIN_ROBOT_RADII = 8
"""Width left beside the two station radii, in robot radii: the station queues and their joins lie there."""

STORAGE_BLOCK_COLUMNS = 5
"""Every fifth column is a gap between storage blocks."""

ROW_PERIOD = 10
"""The row pattern of aisles and storage repeats every ten rows (and one-way columns every ten columns)."""

STORAGE_ROW_PHASES = frozenset({2, 3, 5, 6, 8, 9})
WEST_ROW_PHASES = frozenset({0, 4})
EAST_ROW_PHASES = frozenset({1, 7})

QUEUE_OFFSET_STATION_RADII = 2.5
"""A station's approach and exit waypoints lie this many station radii from its centre along y."""

MIN_COLUMNS, MIN_ROWS = 5, 3
"""The smallest grid with a storage spot: column 2 must be at most ``columns - 3``, row 2 must exist."""


class WaypointKind(IntEnum):
    """What a waypoint is; station waypoints say which station in ``letter_station`` or ``word_station``."""

    AISLE = 0
    SPOT = 1
    APPROACH = 2
    CENTRE = 3
    EXIT = 4


@dataclass(frozen=True)
class WaypointGrid:
    """The shape of the grid: ``rows x columns`` nodes, ``spacing`` apart, the first at ``(x0, y0)``.

    The spacing is a bucket diameter plus two tolerances (pickup reaches), so stored buckets on neighbouring
    nodes keep a gap of two reaches.
    """

    columns: int
    rows: int
    spacing: float
    x0: float
    y0: float

    @classmethod
    def fit(cls, config: WorldConfig) -> WaypointGrid:
        """The reference grid of a world: as many nodes as fit the placeable area, centred in the map.

        Raises:
            ValueError: The grid has fewer than 5 columns or 3 rows, so no storage spot fits; the message
                names the keys that size it.
        """
        width = config.map_width - 2 * config.station_radius - MARGIN_ROBOT_RADII * config.robot_radius
        height = config.map_height - 2 * config.robot_radius
        spacing = 2 * config.bucket_radius + 2 * config.tolerance
        columns = math.floor(width / spacing) if width > 0 else 0
        rows = math.floor(height / spacing) if height > 0 else 0
        if columns < MIN_COLUMNS:
            raise ValueError(
                f"map_width={config.map_width!r} is invalid: the greedy layout needs at least {MIN_COLUMNS} "
                f"grid columns for one storage block, and floor((map_width - 2 station_radius - "
                f"{MARGIN_ROBOT_RADII} robot_radius) / (2 bucket_radius + 2 tolerance)) = {columns}"
            )
        if rows < MIN_ROWS:
            raise ValueError(
                f"map_height={config.map_height!r} is invalid: the greedy layout needs at least {MIN_ROWS} "
                f"grid rows for one storage block, and floor((map_height - 2 robot_radius) / "
                f"(2 bucket_radius + 2 tolerance)) = {rows}"
            )
        x0 = (config.map_width - width + spacing) / 2
        y0 = (config.map_height - height + spacing) / 2
        return cls(columns, rows, spacing, x0, y0)

    def row_directions(self) -> npt.NDArray[np.int8]:
        """Direction of each row's horizontal edges, shape (rows,): +1 east (+x), -1 west, 0 both ways."""
        phase = np.arange(self.rows) % ROW_PERIOD
        east, west = np.isin(phase, list(EAST_ROW_PHASES)), np.isin(phase, list(WEST_ROW_PHASES))
        return east.astype(np.int8) - west.astype(np.int8)

    def column_directions(self) -> npt.NDArray[np.int8]:
        """Direction of each column's vertical edges, shape (columns,): +1 towards +y, -1 towards -y, 0 both.

        The two left and two right columns are the outer ring (up, down ... up, down) and win over the
        periodic cross aisles, which alternate +y (phase 5) and -y (phase 0) every block.
        """
        j = np.arange(self.columns)
        phase = j % (2 * STORAGE_BLOCK_COLUMNS)
        directions = np.where(phase == STORAGE_BLOCK_COLUMNS, 1, np.where(phase == 0, -1, 0)).astype(np.int8)
        directions[[0, 1, self.columns - 2, self.columns - 1]] = (1, -1, 1, -1)
        return directions

    def storage_mask(self) -> npt.NDArray[np.bool_]:
        """Which grid nodes are storage spots, shape (rows, columns).

        Storage rows come in pairs between aisle rows; storage columns are the inner ones but every fifth.
        """
        i, j = np.arange(self.rows), np.arange(self.columns)
        rows = np.isin(i % ROW_PERIOD, list(STORAGE_ROW_PHASES))
        columns = (j >= 2) & (j <= self.columns - 3) & (j % STORAGE_BLOCK_COLUMNS != 0)
        return rows[:, None] & columns[None, :]


@dataclass(frozen=True, eq=False)
class WaypointLayout:
    """The waypoint graph of the greedy world, as read-only arrays (see the module docstring for the order).

    Attributes:
        grid: The grid's shape.
        positions: Waypoint positions, map units, shape (n_waypoints, 2).
        kind: :class:`WaypointKind` of each waypoint, shape (n_waypoints,).
        letter_station: Letter station a waypoint belongs to (its approach, centre or exit), else -1.
        word_station: Word station a waypoint belongs to, else -1.
        letter_queues: Per letter station its (approach, centre, exit) waypoints, shape (n, 3); robots pass
            them towards +y.
        word_queues: Per word station its (approach, centre, exit) waypoints, shape (n, 3); passed towards -y.
        letter_joins: Per letter station the column-0 node that leads into its approach and the one its
            exit leads to, shape (n, 2).
        word_joins: The same for word stations, with nodes of the last column.
        out_offsets: Out-edges of waypoint w are ``out_offsets[w]:out_offsets[w + 1]`` of the edge arrays
            (compressed rows, for the kernel), shape (n_waypoints + 1,).
        edge_target: Head of each edge, sorted by tail then head, shape (n_edges,).
        edge_weight: Length of each edge, map units, shape (n_edges,).
    """

    grid: WaypointGrid
    positions: FloatArray
    kind: npt.NDArray[np.int8]
    letter_station: IntArray
    word_station: IntArray
    letter_queues: IntArray
    word_queues: IntArray
    letter_joins: IntArray
    word_joins: IntArray
    out_offsets: IntArray
    edge_target: IntArray
    edge_weight: FloatArray

    @classmethod
    def from_config(cls, config: WorldConfig) -> WaypointLayout:
        """Build the layout of a world (``docs/greedy-world.md`` sections 2.1-2.5).

        Raises:
            ValueError: The config is invalid, the map is too small for a storage block, some waypoint
                cannot be routed to or from (on maps whose top grid row breaks the aisle pattern), or there
                are more buckets than storage spots.
        """
        config.validate()
        grid = WaypointGrid.fit(config)
        n_grid = grid.rows * grid.columns
        j, i = np.meshgrid(np.arange(grid.columns), np.arange(grid.rows))
        node = i * grid.columns + j
        grid_xy = np.column_stack((grid.x0 + grid.spacing * j.ravel(), grid.y0 + grid.spacing * i.ravel()))
        sources, targets = _grid_edges(node, grid.row_directions(), grid.column_directions())

        inset = max(config.station_radius, config.robot_radius)
        offset = QUEUE_OFFSET_STATION_RADII * config.station_radius
        # Letter stations are passed towards +y, word stations towards -y: approach and exit swap sides.
        letter_xy = _station_queue_xy(inset, config.map_height, config.n_letter_stations, offset)
        word_xy = _station_queue_xy(
            config.map_width - inset, config.map_height, config.n_word_stations, -offset
        )
        n_letter, n_word = config.n_letter_stations, config.n_word_stations
        letter_queues = n_grid + np.arange(3 * n_letter).reshape(n_letter, 3)
        word_queues = n_grid + 3 * n_letter + np.arange(3 * n_word).reshape(n_word, 3)
        positions = np.vstack((grid_xy, letter_xy.reshape(-1, 2), word_xy.reshape(-1, 2)))
        letter_joins = _joins(positions, node[:, 0], letter_queues)
        word_joins = _joins(positions, node[:, -1], word_queues)
        for queues, joins in ((letter_queues, letter_joins), (word_queues, word_joins)):
            sources = np.concatenate((sources, joins[:, 0], queues[:, 0], queues[:, 1], queues[:, 2]))
            targets = np.concatenate((targets, queues[:, 0], queues[:, 1], queues[:, 2], joins[:, 1]))

        kind = np.full(len(positions), WaypointKind.AISLE, dtype=np.int8)
        kind[:n_grid][grid.storage_mask().ravel()] = WaypointKind.SPOT
        letter_station = np.full(len(positions), -1, dtype=np.int64)
        word_station = np.full(len(positions), -1, dtype=np.int64)
        for queues, station in ((letter_queues, letter_station), (word_queues, word_station)):
            kind[queues] = (WaypointKind.APPROACH, WaypointKind.CENTRE, WaypointKind.EXIT)
            station[queues] = np.arange(len(queues))[:, None]

        offsets, heads = _compressed_rows(len(positions), sources, targets)
        tails = np.repeat(np.arange(len(positions)), np.diff(offsets))
        weights = np.hypot(*(positions[heads] - positions[tails]).T)
        arrays = (positions, kind, letter_station, word_station, letter_queues, word_queues)
        more = (letter_joins, word_joins, offsets, heads, weights)
        for array in (*arrays, *more):
            array.flags.writeable = False
        layout = cls(grid, *arrays, *more)
        layout._check(config)
        return layout

    @property
    def n_waypoints(self) -> int:
        """Waypoints in all: grid nodes and three per station."""
        return len(self.positions)

    @property
    def n_edges(self) -> int:
        """Directed edges in all."""
        return len(self.edge_target)

    @property
    def edge_source(self) -> IntArray:
        """Tail of each edge, shape (n_edges,) (expanded from ``out_offsets``)."""
        return np.repeat(np.arange(self.n_waypoints), np.diff(self.out_offsets))

    @property
    def is_spot(self) -> BoolArray:
        """Which waypoints are storage spots, whether or not a bucket is on them."""
        return self.kind == WaypointKind.SPOT

    @property
    def spots(self) -> IntArray:
        """Storage spot waypoints in waypoint order."""
        return np.flatnonzero(self.is_spot)

    def grid_node(self, row: int, column: int) -> int:
        """Waypoint index of grid node (row, column)."""
        if not (0 <= row < self.grid.rows and 0 <= column < self.grid.columns):
            raise ValueError(
                f"grid node ({row}, {column}) is outside the {self.grid.rows} x {self.grid.columns} grid"
            )
        return row * self.grid.columns + column

    def out_neighbours(self, waypoint: int) -> IntArray:
        """Heads of a waypoint's out-edges, ascending."""
        return self.edge_target[self.out_offsets[waypoint] : self.out_offsets[waypoint + 1]]

    def nearest_waypoint(self, point: npt.ArrayLike) -> int:
        """The waypoint nearest to a point (map units); see :func:`nearest`."""
        return nearest(self.positions, point)

    def reachable(self, start: int, allowed: BoolArray | None = None, backwards: bool = False) -> BoolArray:
        """Waypoints reachable from ``start`` along edges, or against them if ``backwards``."""
        sources, targets = self.edge_source, self.edge_target
        if backwards:
            sources, targets = targets, sources
        return reachable(self.n_waypoints, sources, targets, start, allowed)

    def initial_bucket_spots(self, n_buckets: int, rng: np.random.Generator) -> IntArray:
        """Spot waypoint of each bucket at the start, shape (n_buckets,): distinct spots drawn uniformly.

        The reference fills spots in the JVM's hash order, so which spots start empty varies between JVM
        runs and cannot be matched; a seeded draw keeps it arbitrary but reproducible (section 2.7).
        """
        spots = self.spots
        if not 0 <= n_buckets <= len(spots):
            raise ValueError(
                f"n_buckets={n_buckets!r} is invalid: must be at most the {len(spots)} storage spots"
            )
        drawn: IntArray = rng.permutation(spots)[:n_buckets]
        return drawn

    def _check(self, config: WorldConfig) -> None:
        # A loaded robot passes no storage spot but its destination (section 4), so the other waypoints must
        # be strongly connected and every spot needs an edge from one of them and an edge to one; then the
        # whole graph is strongly connected too. The reference checks nothing: on maps whose top row breaks
        # the aisle pattern its robots would wait for ever for a route.
        aisles = ~self.is_spot
        start = int(np.flatnonzero(aisles)[0])
        forwards, backwards = self.reachable(start, aisles), self.reachable(start, aisles, backwards=True)
        tails, heads = self.edge_source, self.edge_target
        leads_to_aisle = np.zeros(self.n_waypoints, dtype=bool)
        leads_to_aisle[tails[aisles[heads]]] = True
        entered_from_aisle = np.zeros(self.n_waypoints, dtype=bool)
        entered_from_aisle[heads[aisles[tails]]] = True
        spot_ok = leads_to_aisle & entered_from_aisle
        stranded = np.flatnonzero(np.where(aisles, ~(forwards & backwards), ~spot_ok))
        if len(stranded):
            x, y = self.positions[stranded[0]]
            raise ValueError(
                f"map_height={config.map_height!r} is invalid: its {self.grid.rows} x {self.grid.columns} "
                f"waypoint grid leaves {len(stranded)} waypoints, the first at ({x:g}, {y:g}), unroutable "
                "for a robot carrying a bucket; a grid always routes when its top row is an eastbound "
                "aisle, i.e. when floor((map_height - 2 robot_radius) / (2 bucket_radius + 2 tolerance)) "
                f"mod {ROW_PERIOD} is 2 or 8"
            )
        if config.n_buckets > len(self.spots):
            raise ValueError(
                f"n_buckets={config.n_buckets!r} is invalid: must be at most the {len(self.spots)} storage "
                "spots of the greedy layout"
            )


def nearest(positions: FloatArray, point: npt.ArrayLike) -> int:
    """Index of the position nearest to ``point``; on a tie the first, as a scan keeping strictly nearer ones.

    Lengths are compared, as in the reference's scan, rather than their squares, which round differently.
    """
    delta = np.asarray(positions, dtype=np.float64) - np.asarray(point, dtype=np.float64)
    return int(np.argmin(np.hypot(delta[:, 0], delta[:, 1])))


def reachable(
    n: int, sources: IntArray, targets: IntArray, start: int, allowed: BoolArray | None = None
) -> BoolArray:
    """Nodes reachable from ``start`` over directed edges ``sources[k] -> targets[k]``, shape (n,).

    Nodes outside ``allowed`` are never entered (``start`` is always reached), which is how a loaded robot's
    graph leaves out the storage spots.
    """
    offsets, heads = _compressed_rows(n, sources, targets)
    enterable = np.ones(n, dtype=bool) if allowed is None else np.asarray(allowed, dtype=bool)
    seen = np.zeros(n, dtype=bool)
    seen[start] = True
    frontier = deque([start])
    while frontier:
        node = frontier.popleft()
        for head in heads[offsets[node] : offsets[node + 1]]:
            if enterable[head] and not seen[head]:
                seen[head] = True
                frontier.append(int(head))
    return seen


def _compressed_rows(n: int, sources: IntArray, targets: IntArray) -> tuple[IntArray, IntArray]:
    """(offsets, heads) of directed edges in compressed rows, each row's heads ascending."""
    order = np.lexsort((targets, sources))
    offsets = np.concatenate(([0], np.cumsum(np.bincount(sources, minlength=n))))
    return offsets.astype(np.int64), np.asarray(targets, dtype=np.int64)[order]


def _grid_edges(
    node: IntArray, row_directions: npt.NDArray[np.int8], column_directions: npt.NDArray[np.int8]
) -> tuple[IntArray, IntArray]:
    """(sources, targets) of the grid's edges: 4-neighbours, one way or both as the row or column says."""
    pairs = [
        (node[:, :-1], node[:, 1:], np.broadcast_to(row_directions[:, None], node[:, 1:].shape)),
        (node[:-1, :], node[1:, :], np.broadcast_to(column_directions[None, :], node[1:, :].shape)),
    ]
    sources, targets = [], []
    for low, high, direction in pairs:
        forwards, backwards = direction >= 0, direction <= 0
        sources += [low[forwards], high[backwards]]
        targets += [high[forwards], low[backwards]]
    return np.concatenate(sources), np.concatenate(targets)


def _station_queue_xy(x: float, height: float, n: int, offset: float) -> FloatArray:
    """Approach, centre and exit of n stations on the line ``x``, evenly spread in y, shape (n, 3, 2)."""
    y = height * np.arange(1, n + 1) / (n + 1)
    ys = y[:, None] + np.array([-offset, 0.0, offset])[None, :]
    return np.stack((np.full_like(ys, x), ys), axis=-1)


def _joins(positions: FloatArray, column: IntArray, queues: IntArray) -> IntArray:
    """Per station the node of ``column`` nearest its approach and the one nearest its exit, shape (n, 2)."""
    column_xy = positions[column]
    return np.array(
        [
            [column[nearest(column_xy, positions[q[0]])], column[nearest(column_xy, positions[q[2]])]]
            for q in queues
        ],
        dtype=np.int64,
    ).reshape(-1, 2)
