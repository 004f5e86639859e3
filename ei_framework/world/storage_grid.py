"""The bucket storage grid: the reference's formula for its cells, from the world's sizes alone.

The usable area leaves, along x, a station radius plus 8 bucket radii at each side (so stored buckets keep
clear of the stations and of the station approach lanes) and, along y, 4 bucket radii at each side. Its
columns are chosen so that cells are as close to square as possible for the number of buckets:
``columns = floor(w / sqrt(w * h / n))``, and ``rows = ceil(n / columns)``. Buckets fill it row by row with
x varying fastest.

It takes plain numbers rather than a ``WorldConfig``, so that the config can check its geometry with it
and ``layout`` can use both without an import cycle.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

FloatArray = npt.NDArray[np.float64]


@dataclass(frozen=True)
class StorageGrid:
    """The rectangle of bucket storage cells; cell ``i`` is in row ``i // columns``, column ``i % columns``.

    Attributes:
        origin_x: x of the grid's lower-left corner, map units.
        origin_y: y of the grid's lower-left corner, map units.
        usable_width: Extent of the grid along x, map units.
        usable_height: Extent of the grid along y, map units.
        columns: Cells per row.
        rows: Rows of cells.
    """

    origin_x: float
    origin_y: float
    usable_width: float
    usable_height: float
    columns: int
    rows: int

    @classmethod
    def fit(
        cls, map_width: float, map_height: float, station_radius: float, bucket_radius: float, n_buckets: int
    ) -> StorageGrid:
        """The reference grid for a map and a bucket count (lengths in map units).

        The column count is clamped to [1, n_buckets]; the reference formula would give 0 columns (and
        divide by zero) for a single bucket on a tall map, and more columns than buckets on a very wide one.
        """
        margin_x = station_radius + 8 * bucket_radius
        margin_y = 4 * bucket_radius
        width = map_width - 2 * margin_x
        height = map_height - 2 * margin_y
        if width <= 0 or height <= 0:
            columns = 1
        else:
            columns = min(max(1, math.floor(width / math.sqrt(width * height / n_buckets))), n_buckets)
        rows = math.ceil(n_buckets / columns)
        return cls(margin_x, margin_y, width, height, columns, rows)

    @property
    def cell_width(self) -> float:
        """Cell extent along x, map units."""
        return self.usable_width / self.columns

    @property
    def cell_height(self) -> float:
        """Cell extent along y, map units."""
        return self.usable_height / self.rows

    @property
    def n_cells(self) -> int:
        """Cells in the grid, at least the number of buckets."""
        return self.columns * self.rows

    def centres(self) -> FloatArray:
        """Centres of all cells in storage order (row by row, x fastest), shape (n_cells, 2)."""
        cells = np.arange(self.n_cells)
        x = self.origin_x + (cells % self.columns + 0.5) * self.cell_width
        y = self.origin_y + (cells // self.columns + 0.5) * self.cell_height
        return np.column_stack((x, y))
