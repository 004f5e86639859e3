"""Input arrays at any byte offset: numpy makes misaligned float64 views; the kernel must read them safely.

Reading one through a double* is undefined behaviour (UBSan reports it, tests/run_sanitizers.sh runs this file
under UBSan); the bindings copy such input into aligned storage, so the answers equal those of aligned input.
"""

import numpy as np

from ei_framework import _kernel as k

W, H = 200.0, 300.0
MAP = k.MapRect(W, H)


def misaligned(a: np.ndarray) -> np.ndarray:
    """A C-contiguous float64 view of a copy of ``a`` that starts one byte into its buffer."""
    buffer = np.zeros(a.nbytes + 1, dtype=np.uint8)
    view = buffer[1:].view(np.float64).reshape(a.shape)
    view[...] = a
    assert not view.flags.aligned and view.flags.c_contiguous
    return view


def scene(n: int = 40, seed: int = 3) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    return rng.uniform((10, 10), (W - 10, H - 10), (n, 2)), rng.uniform(3, 5, n)


def test_pairs_and_neighbours_of_misaligned_input_equal_the_aligned_answer():
    centres, radii = scene()
    aligned, shifted = k.Discs(centres, radii), k.Discs(misaligned(centres), misaligned(radii))
    expected = k.pairs_within(aligned, MAP, 30.0)
    assert len(expected) > 0
    np.testing.assert_array_equal(k.pairs_within(shifted, MAP, 30.0), expected)
    query = k.NeighbourQuery((100.0, 150.0), 4.0, 40.0)
    np.testing.assert_array_equal(k.neighbours_of(shifted, MAP, query), k.neighbours_of(aligned, MAP, query))


def test_a_fleet_built_from_misaligned_input_equals_one_built_from_aligned_input():
    centres = np.array([[20.0 + 30 * i, 50.0] for i in range(5)])
    radii = np.full(5, 4.0)
    buckets = np.array([[100.0, 200.0]])
    a = k.Fleet(k.FleetParams(), k.Discs(centres, radii), k.Discs(buckets, np.array([4.0])))
    b = k.Fleet(
        k.FleetParams(),
        k.Discs(misaligned(centres), misaligned(radii)),
        k.Discs(misaligned(buckets), misaligned(np.array([4.0]))),
    )
    for fleet in (a, b):
        for robot in range(5):
            fleet.move_to(robot, 100.0, 250.0)
        fleet.set_reflex(-1, k.CONFLICT, k.Reflex(k.REFLEX_EVADE, 0.25))
        fleet.set_reflex(-1, k.BLOCKED, k.Reflex(k.REFLEX_EVADE))
        while fleet.advance(5.0) is not None:
            pass
    np.testing.assert_array_equal(a.positions, b.positions)
    np.testing.assert_array_equal(a.bucket_positions, b.bucket_positions)


def test_gap_seeking_and_dynamic_window_obstacles_read_misaligned_input():
    centres, radii = scene(8)
    query = k.BestEvadeQuery((100.0, 150.0), 0.3, radius=200.0)
    heading = k.best_evade_heading(k.Discs(centres, radii), MAP, query)
    assert k.best_evade_heading(k.Discs(misaligned(centres), misaligned(radii)), MAP, query) == heading
    velocities = np.tile([1.0, -2.0], (8, 1))
    robot = k.DynamicWindowRobot((100.0, 150.0), (0.0, 0.0), 4.0, (150.0, 150.0))
    params = k.DynamicWindowParams()
    expected = k.evaluate_dynamic_window(
        robot, k.MovingDiscs(centres, velocities, radii), k.MapRect(W, H), params
    )
    got = k.evaluate_dynamic_window(
        robot,
        k.MovingDiscs(misaligned(centres), misaligned(velocities), misaligned(radii)),
        k.MapRect(W, H),
        params,
    )
    assert (got.found, got.heading, got.speed, got.score) == (
        expected.found,
        expected.heading,
        expected.speed,
        expected.score,
    )
