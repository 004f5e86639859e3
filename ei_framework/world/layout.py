"""Where things are: station positions, the bucket storage grid's cells and its FIFO of free spots.

The grid's shape is the reference's formula (:class:`~ei_framework.world.storage_grid.StorageGrid`).
"""

from __future__ import annotations

import dataclasses
import math
from collections import deque
from collections.abc import Iterable

import numpy as np
import numpy.typing as npt

from ei_framework.world.config import WorldConfig
from ei_framework.world.storage_grid import StorageGrid

FloatArray = npt.NDArray[np.float64]


def storage_grid(config: WorldConfig) -> StorageGrid:
    """The reference storage grid of a world (see :meth:`StorageGrid.fit`)."""
    return StorageGrid.fit(
        config.map_width, config.map_height, config.station_radius, config.bucket_radius, config.n_buckets
    )


def letter_station_positions(config: WorldConfig) -> FloatArray:
    """Letter station centres on the left edge, evenly spread in y, shape (n_letter_stations, 2)."""
    return _edge_positions(config.station_radius, config.map_height, config.n_letter_stations)


def word_station_positions(config: WorldConfig) -> FloatArray:
    """Word station centres on the right edge, evenly spread in y, shape (n_word_stations, 2)."""
    x = config.map_width - config.station_radius
    return _edge_positions(x, config.map_height, config.n_word_stations)


def _edge_positions(x: float, height: float, n: int) -> FloatArray:
    y = height * np.arange(1, n + 1) / (n + 1)
    return np.column_stack((np.full(n, x), y))


def initial_bucket_positions(config: WorldConfig) -> FloatArray:
    """Start positions of the buckets: the first n_buckets cells, shape (n_buckets, 2)."""
    return storage_grid(config).centres()[: config.n_buckets]


def initial_robot_positions(
    config: WorldConfig,
    n_robots: int,
    rng: np.random.Generator,
    max_attempts_per_robot: int = 10_000,
    *,
    stations: FloatArray | None = None,
    buckets: FloatArray | None = None,
) -> FloatArray:
    """Uniformly random robot start positions, shape (n_robots, 2), as the reference places robots.

    Each robot's disc lies inside the map and is clear of every station disc, every stored bucket disc
    and every robot placed before it (touching counts as overlap, as in the collision test), so the
    first step starts without collisions. Rejection sampling keeps the positions uniform over the
    free area. ``stations`` and ``buckets`` (centres, shape (n, 2)) default to the simple world's; the greedy
    world passes its own (``docs/greedy-world.md`` section 2.8: the same rule around its stored buckets).

    Raises:
        ValueError: A robot found no free position within ``max_attempts_per_robot`` draws (the map is
            too crowded for that many robots).
    """
    r = config.robot_radius
    if stations is None:
        stations = np.vstack((letter_station_positions(config), word_station_positions(config)))
    if buckets is None:
        buckets = initial_bucket_positions(config)
    centres = np.vstack((stations, buckets))
    clearances = np.concatenate(
        (np.full(len(stations), r + config.station_radius), np.full(len(buckets), r + config.bucket_radius))
    )
    placed = np.empty((n_robots, 2))
    low, high = np.array([r, r]), np.array([config.map_width - r, config.map_height - r])
    for i in range(n_robots):
        for _ in range(max_attempts_per_robot):
            candidate = rng.uniform(low, high)
            clear = np.all(np.hypot(*(centres - candidate).T) > clearances)
            if clear and np.all(np.hypot(*(placed[:i] - candidate).T) > 2 * r):
                placed[i] = candidate
                break
        else:
            raise ValueError(f"n_robots={n_robots} is invalid: robot {i} found no free start position")
    return placed


class StorageSpots:
    """The storage spots of the grid and the FIFO of free ones.

    A bucket that leaves for a station keeps its spot until its station task is done; the caller then
    releases it. A returning bucket is sent to the oldest free spot, which is why buckets migrate around
    the grid. Spots are cell indices of :class:`StorageGrid`.
    """

    def __init__(self, config: WorldConfig) -> None:
        grid = storage_grid(config)
        self._centres = grid.centres()
        n_buckets = config.n_buckets
        empty = list(range(n_buckets, grid.n_cells))
        if config.storage_registers_one_empty_cell:
            empty = empty[:1]
        self._spots = np.arange(n_buckets + len(empty))
        self._free: deque[int] = deque(empty)
        # Bucket i starts in cell i; None while it is away from storage or travelling to a reserved spot.
        self._spot_of_bucket: list[int | None] = list(range(n_buckets))

    @property
    def spots(self) -> npt.NDArray[np.int64]:
        """Cell indices of all registered storage spots (occupied or free)."""
        return self._spots

    @property
    def n_spots(self) -> int:
        """Registered storage spots; 69 in the reference world because of the registration bug."""
        return len(self._spots)

    def position(self, spot: int) -> FloatArray:
        """Centre of a spot, map units, shape (2,)."""
        centre: FloatArray = self._centres[spot]
        return centre

    def free_spots(self) -> list[int]:
        """Free spots, oldest first."""
        return list(self._free)

    def spot_of(self, bucket: int) -> int | None:
        """The spot a bucket holds (stored there, or away on a station task), None if it holds none."""
        return self._spot_of_bucket[bucket]

    def reserve_oldest(self) -> int | None:
        """Take the oldest free spot for a returning bucket, or None if no spot is free."""
        return self._free.popleft() if self._free else None

    def reserve(self, spot: int) -> bool:
        """Take a specific free spot (allocators that store by distance); False if it is not free.

        Removing from the middle of the FIFO costs O(free spots), which stays small because the grid
        has barely more spots than buckets.
        """
        try:
            self._free.remove(spot)
        except ValueError:
            return False
        return True

    def store(self, bucket: int, spot: int) -> None:
        """Record that a bucket now holds a spot reserved for it.

        Raises:
            ValueError: The bucket already holds a spot, or the spot is still in the free FIFO.
        """
        if self._spot_of_bucket[bucket] is not None:
            raise ValueError(f"bucket {bucket} already holds spot {self._spot_of_bucket[bucket]}")
        if spot in self._free:
            raise ValueError(f"spot {spot} is free; reserve it before storing a bucket there")
        self._spot_of_bucket[bucket] = spot

    def release(self, bucket: int) -> int:
        """Free the spot of a bucket whose station task is done; the spot joins the back of the FIFO.

        Raises:
            ValueError: The bucket holds no spot.
        """
        spot = self._spot_of_bucket[bucket]
        if spot is None:
            raise ValueError(f"bucket {bucket} holds no storage spot")
        self._spot_of_bucket[bucket] = None
        self._free.append(spot)
        return spot

    def held_spots(self) -> Iterable[int]:
        """Spots currently held by a bucket, in bucket order."""
        return (spot for spot in self._spot_of_bucket if spot is not None)


def scaled(config: WorldConfig, factor: float) -> WorldConfig:
    """Scale the world by ``factor`` at constant density, for benchmarks with ``factor`` times the robots.

    Map width and height grow by sqrt(factor), so the area grows by factor; the numbers of letter stations,
    word stations and buckets are multiplied by factor and rounded (at least 1 each). Object sizes, times,
    speeds and capacities are unchanged. The storage grid is not scaled but recomputed by the same formula
    as the reference (:func:`storage_grid`) for the new map and bucket count; since its margins are fixed
    lengths, the storage area grows slightly faster than factor and buckets end up slightly less dense.

    Stations stay on the left and right edges, whose length grows only by sqrt(factor) while their number
    grows by factor: beyond factor ~18 neighbouring word stations overlap (allowed, as stations are not
    obstacles, but their approach points crowd together).

    Raises:
        ValueError: factor is not a finite number > 0, or the scaled world is invalid.
    """
    if not (isinstance(factor, (int, float)) and math.isfinite(factor) and factor > 0):
        raise ValueError(f"factor={factor!r} is invalid: must be a finite number > 0")
    side = math.sqrt(factor)
    result = dataclasses.replace(
        config,
        map_width=config.map_width * side,
        map_height=config.map_height * side,
        n_letter_stations=max(1, round(config.n_letter_stations * factor)),
        n_word_stations=max(1, round(config.n_word_stations * factor)),
        n_buckets=max(1, round(config.n_buckets * factor)),
    )
    return result.validate()
