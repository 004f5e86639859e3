"""Shared scene builders for the kernel tests."""

import numpy as np
import pytest


def place_apart(
    rng: np.random.Generator, count: int, width: float, height: float, radius: float, spacing: float
) -> np.ndarray:
    """Random centres of discs of `radius` inside the map with pairwise centre distance > spacing."""
    cell = spacing
    columns, rows = int(width // cell) + 1, int(height // cell) + 1
    grid: dict[tuple[int, int], list[int]] = {}
    out = np.empty((count, 2))
    placed = 0
    attempts = 0
    while placed < count:
        attempts += 1
        if attempts > 200 * count + 1000:
            raise RuntimeError("scene too dense to place")
        p = rng.uniform((radius, radius), (width - radius, height - radius))
        cx, cy = int(p[0] // cell), int(p[1] // cell)
        clear = True
        for nx in range(max(cx - 1, 0), min(cx + 2, columns)):
            for ny in range(max(cy - 1, 0), min(cy + 2, rows)):
                for k in grid.get((nx, ny), ()):
                    if np.hypot(*(out[k] - p)) <= spacing:
                        clear = False
        if clear:
            out[placed] = p
            grid.setdefault((cx, cy), []).append(placed)
            placed += 1
    return out


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(20240611)


@pytest.fixture
def place():
    """The non-overlapping placement helper, as a fixture so test modules need not import conftest."""
    return place_apart
