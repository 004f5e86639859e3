import math

import numpy as np
import pytest

from ei_framework.world.config import WorldConfig
from ei_framework.world.layout import (
    StorageSpots,
    initial_bucket_positions,
    initial_robot_positions,
    letter_station_positions,
    scaled,
    storage_grid,
    word_station_positions,
)


def test_station_positions():
    c = WorldConfig()
    assert np.allclose(letter_station_positions(c), [[5, 75], [5, 150], [5, 225]])
    expected_y = [37.5, 75, 112.5, 150, 187.5, 225, 262.5]
    assert np.allclose(word_station_positions(c), [[195, y] for y in expected_y])


def test_storage_grid_is_5_by_14_cells_of_25_2_by_19_14():
    g = storage_grid(WorldConfig())
    assert (g.usable_width, g.usable_height) == (126, 268)
    assert (g.columns, g.rows, g.n_cells) == (5, 14, 70)
    assert math.isclose(g.cell_width, 25.2)
    assert math.isclose(g.cell_height, 19.142857142857142)
    centres = g.centres()
    assert np.allclose(np.unique(centres[:, 0]), [49.6, 74.8, 100.0, 125.2, 150.4])
    ys = np.unique(centres[:, 1])
    assert len(ys) == 14
    assert np.allclose(ys, 25.5714286 + 19.1428571 * np.arange(14))
    assert math.isclose(ys[-1], 274.4285714, rel_tol=1e-9)


def test_initial_buckets_fill_row_by_row_x_fastest():
    p = initial_bucket_positions(WorldConfig())
    assert p.shape == (68, 2)
    assert np.allclose(
        p[:6],
        [
            [49.6, 25.5714286],
            [74.8, 25.5714286],
            [100, 25.5714286],
            [125.2, 25.5714286],
            [150.4, 25.5714286],
            [49.6, 44.7142857],
        ],
    )
    last_row = p[p[:, 1] > 274]
    assert np.allclose(last_row[:, 0], [49.6, 74.8, 100.0])  # 13 full rows plus 3 buckets


def test_storage_cells_stay_clear_of_stations():
    c = WorldConfig()
    centres = storage_grid(c).centres()
    stations = np.vstack((letter_station_positions(c), word_station_positions(c)))
    gaps = np.linalg.norm(centres[:, None, :] - stations[None, :, :], axis=2)
    assert gaps.min() > c.station_radius + c.bucket_radius


def test_quirk_registers_only_one_empty_spot():
    spots = StorageSpots(WorldConfig())
    assert spots.n_spots == 69
    assert spots.free_spots() == [68]
    assert np.allclose(spots.position(68), [125.2, 274.4285714])
    assert 69 not in spots.spots  # (150.4, 274.43) is never used


def test_clean_behaviour_registers_every_empty_spot():
    spots = StorageSpots(WorldConfig(storage_registers_one_empty_cell=False))
    assert spots.n_spots == 70
    assert spots.free_spots() == [68, 69]


def test_free_spots_are_a_fifo_so_buckets_migrate():
    spots = StorageSpots(WorldConfig())
    assert spots.spot_of(3) == 3
    # Bucket 3 leaves for a station; its spot stays held until the task is done.
    assert spots.free_spots() == [68]
    assert spots.release(3) == 3
    assert spots.spot_of(3) is None
    assert spots.free_spots() == [68, 3]
    with pytest.raises(ValueError, match="holds no storage spot"):
        spots.release(3)
    # The returning bucket is sent to the oldest free spot, not back home.
    target = spots.reserve_oldest()
    assert target == 68
    spots.store(3, target)
    assert spots.spot_of(3) == 68
    assert spots.free_spots() == [3]
    assert spots.reserve_oldest() == 3
    assert spots.reserve_oldest() is None
    with pytest.raises(ValueError, match="already holds"):
        spots.store(3, 3)


def test_store_requires_a_reserved_spot():
    spots = StorageSpots(WorldConfig())
    spots.release(0)
    with pytest.raises(ValueError, match="free"):
        spots.store(0, 68)


def test_scaled_world_keeps_density():
    c = scaled(WorldConfig(), 4)
    assert (c.map_width, c.map_height) == (400, 600)
    assert (c.n_letter_stations, c.n_word_stations, c.n_buckets) == (12, 28, 272)
    assert (c.robot_radius, c.bucket_capacity, c.bucket_to_letter_time) == (4, 52, 2)
    # Grid by hand: area 326 x 568; floor(326 / sqrt(326 * 568 / 272)) = floor(12.49) = 12;
    # ceil(272 / 12) = 23.
    g = storage_grid(c)
    assert (g.usable_width, g.usable_height, g.columns, g.rows) == (326, 568, 12, 23)
    assert StorageSpots(c).n_spots == 273


def test_scaled_to_a_thousand_robots_scale_world_is_valid():
    c = scaled(WorldConfig(), 50)
    assert math.isclose(c.map_width * c.map_height, 50 * 200 * 300)
    assert c.n_buckets == 3400
    assert storage_grid(c).n_cells >= 3400


@pytest.mark.parametrize("factor", [0, -1, math.nan, math.inf])
def test_scaled_rejects_bad_factors(factor):
    with pytest.raises(ValueError, match=r"^factor="):
        scaled(WorldConfig(), factor)


def test_single_bucket_grid_does_not_divide_by_zero():
    g = storage_grid(WorldConfig(n_buckets=1))
    assert (g.columns, g.rows) == (1, 1)


def test_robot_start_positions_are_clear_of_everything():
    c = WorldConfig()
    p = initial_robot_positions(c, 60, np.random.default_rng(4))
    assert p.shape == (60, 2)
    r = c.robot_radius
    assert (p[:, 0] >= r).all() and (p[:, 0] <= 200 - r).all()
    assert (p[:, 1] >= r).all() and (p[:, 1] <= 300 - r).all()
    robot_gaps = np.linalg.norm(p[:, None] - p[None, :], axis=2) + np.eye(60) * 1e9
    assert robot_gaps.min() > 8
    buckets = initial_bucket_positions(c)
    assert np.linalg.norm(p[:, None] - buckets[None, :], axis=2).min() > 8
    stations = np.vstack((letter_station_positions(c), word_station_positions(c)))
    assert np.linalg.norm(p[:, None] - stations[None, :], axis=2).min() > 9


def test_robot_start_positions_are_uniform_over_free_area():
    # The free area is nearly mirror-symmetric about x = 100, so a single robot lands left or right
    # of it about equally often (an x-biased sampler would not).
    c = WorldConfig()
    many = np.vstack([initial_robot_positions(c, 1, np.random.default_rng(s)) for s in range(1500)])
    left, right = (many[:, 0] < 100).mean(), (many[:, 0] >= 100).mean()
    assert abs(left - right) < 0.1


def test_too_many_robots_are_rejected():
    with pytest.raises(ValueError, match=r"^n_robots=5000 "):
        initial_robot_positions(WorldConfig(), 5000, np.random.default_rng(0), max_attempts_per_robot=50)
