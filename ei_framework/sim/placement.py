"""Initial robot positions: uniformly random, clear of every station, bucket and robot (reference §2)."""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from ei_framework.api.errors import ConfigError

MAX_ATTEMPTS_PER_ROBOT = 2000


def place_robots(
    n: int,
    radius: float,
    width: float,
    height: float,
    obstacles: npt.NDArray[np.float64],
    obstacle_radii: npt.NDArray[np.float64],
    rng: np.random.Generator,
) -> npt.NDArray[np.float64]:
    """Rejection-sample ``n`` robot centres inside the map, discs strictly apart from everything placed.

    Raises:
        ConfigError: The map cannot take that many robots (naming ``robots``).
    """
    placed = np.empty((n, 2))
    fixed = np.asarray(obstacles, dtype=np.float64).reshape(-1, 2)
    fixed_r = np.asarray(obstacle_radii, dtype=np.float64).reshape(-1)
    attempts = 0
    count = 0
    while count < n:
        # Candidates come in batches so that numpy, not Python, does the distance tests.
        batch = rng.uniform((radius, radius), (width - radius, height - radius), size=(64, 2))
        for candidate in batch:
            attempts += 1
            if attempts > MAX_ATTEMPTS_PER_ROBOT * max(n, 1):
                raise ConfigError(
                    f"robots={n}: only {count} robots of radius {radius} could be placed on the "
                    f"{width} x {height} map without overlap; use fewer robots or a larger map"
                )
            if len(fixed) and np.any(np.hypot(*(fixed - candidate).T) <= fixed_r + radius):
                continue
            if count and np.any(np.hypot(*(placed[:count] - candidate).T) <= 2 * radius):
                continue
            placed[count] = candidate
            count += 1
            if count == n:
                break
    return placed
