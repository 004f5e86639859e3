"""Geometry queries of the kernel against brute force and hand-computed cases."""

import math

import numpy as np
import pytest

from ei_framework import _kernel as k

MAP = k.MapRect(200.0, 300.0)


def brute_pairs(centres: np.ndarray, radii: np.ndarray, gap: float) -> np.ndarray:
    """All i < j with |c_i - c_j| - r_i - r_j <= gap, lexicographic, by a chunked double loop in numpy."""
    n = len(centres)
    found = []
    for start in range(0, n, 512):
        block = slice(start, min(start + 512, n))
        d = centres[block, None, :] - centres[None, :, :]
        surface = np.sqrt(d[..., 0] ** 2 + d[..., 1] ** 2) - radii[block, None] - radii[None, :]
        i, j = np.nonzero(surface <= gap)
        i += start
        keep = i < j
        found.append(np.stack([i[keep], j[keep]], axis=1))
    pairs = np.concatenate(found) if found else np.zeros((0, 2), dtype=np.int64)
    order = np.lexsort((pairs[:, 1], pairs[:, 0]))
    return pairs[order]


def random_scene(rng, n, width, height, touching_walls=True):
    radii = rng.uniform(3.0, 5.0, n)
    centres = np.column_stack([rng.uniform(0, width, n), rng.uniform(0, height, n)])
    if touching_walls:
        # Some discs exactly touch a wall, a few centres lie just outside the map.
        m = n // 10
        centres[:m, 0] = radii[:m]
        centres[m : 2 * m, 0] = width - radii[m : 2 * m]
        centres[2 * m : 3 * m, 1] = radii[2 * m : 3 * m]
        centres[3 * m : 4 * m, 1] = height - radii[3 * m : 4 * m]
        centres[4 * m : 4 * m + 5] = np.array([width, height]) + rng.uniform(-3, 3, (5, 2))
    return centres, radii


@pytest.mark.parametrize(
    ("n", "width", "height", "gap"),
    [
        (2000, 200.0, 300.0, 4.0),  # ten times the reference density
        (3000, 400.0, 600.0, 0.0),
        (3000, 400.0, 600.0, 12.5),
        (500, 40.0, 60.0, 4.0),  # heavy overlap
        (1500, 2000.0, 20.0, 4.0),  # a long, thin map
    ],
)
def test_pairs_within_matches_brute_force(rng, n, width, height, gap):
    centres, radii = random_scene(rng, n, width, height)
    got = k.pairs_within(k.Discs(centres, radii), k.MapRect(width, height), gap)
    want = brute_pairs(centres, radii, gap)
    assert got.dtype == np.int32
    assert got.shape[1] == 2
    assert len(want) > 0
    np.testing.assert_array_equal(got, want)


def test_pairs_within_hand_cases():
    centres = np.array([[10.0, 10.0], [22.0, 10.0], [10.0, 22.0], [100.0, 100.0], [100.0, 100.0]])
    discs = k.Discs(centres, np.array([4.0, 4.0, 4.0, 1.0, 1.0]))
    # Surfaces exactly 4 apart count (at most gap); coincident discs count; (1, 2) are 12*sqrt(2)-8 apart.
    np.testing.assert_array_equal(k.pairs_within(discs, MAP, 4.0), [[0, 1], [0, 2], [3, 4]])
    np.testing.assert_array_equal(k.pairs_within(discs, MAP, 3.999), [[3, 4]])
    np.testing.assert_array_equal(
        k.pairs_within(discs, MAP, 12 * math.sqrt(2) - 8 + 1e-9),
        [[0, 1], [0, 2], [1, 2], [3, 4]],
    )


def test_pairs_within_finds_everything_in_one_cluster(rng):
    centres = 100.0 + rng.normal(0.0, 0.5, (300, 2))
    radii = np.full(300, 4.0)
    got = k.pairs_within(k.Discs(centres, radii), MAP, 0.0)
    assert len(got) == 300 * 299 // 2


def test_neighbours_of_matches_brute_force(rng):
    centres, radii = random_scene(rng, 2000, 200.0, 300.0)
    discs = k.Discs(centres, radii)
    for _ in range(200):
        x, y = rng.uniform(-5, 205), rng.uniform(-5, 305)
        radius, gap = rng.uniform(0, 6), rng.uniform(0, 15)
        exclude = int(rng.integers(-1, 2000))
        surface = np.hypot(centres[:, 0] - x, centres[:, 1] - y) - radii - radius
        want = np.nonzero(surface <= gap)[0]
        want = want[want != exclude]
        got = k.neighbours_of(discs, MAP, k.NeighbourQuery((x, y), radius, gap, exclude))
        np.testing.assert_array_equal(got, want)


# ------------------------------------------------------------------ forward cone


def wrap(angle: float) -> float:
    """Angle wrapped to (-pi, pi]."""
    a = math.remainder(angle, 2 * math.pi)
    return a + 2 * math.pi if a <= -math.pi else a


def brute_cone(rc, bc, width, height, robot, heading, carried, half_angle, lookahead, walls, robots, buckets):
    """The reference rule written out: nearest object by centre distance, closer than lookahead, whose
    bearing is within half_angle of the heading; buckets only while carrying (never the own bucket)."""
    p = rc[robot]
    candidates = []

    def offer(kind, index, distance, bearing):
        if distance < lookahead and abs(wrap(bearing - heading)) <= half_angle:
            candidates.append((distance, kind, index))

    if robots:
        for j, c in enumerate(rc):
            if j != robot:
                d = c - p
                offer(k.ROBOT, j, math.hypot(*d), math.atan2(d[1], d[0]))
    if buckets and carried >= 0:
        for j, c in enumerate(bc):
            if j != carried:
                d = c - p
                offer(k.BUCKET, j, math.hypot(*d), math.atan2(d[1], d[0]))
    if walls:
        offer(k.WALL, k.WEST, max(p[0], 0.0), math.pi)
        offer(k.WALL, k.EAST, max(width - p[0], 0.0), 0.0)
        offer(k.WALL, k.SOUTH, max(p[1], 0.0), -math.pi / 2)
        offer(k.WALL, k.NORTH, max(height - p[1], 0.0), math.pi / 2)
    if not candidates:
        return (k.NONE, -1, math.inf)
    distance, kind, index = min(candidates)
    return (kind, index, distance)


def test_nearest_in_cone_matches_brute_force(rng):
    width, height = 60.0, 90.0
    hits = {k.NONE: 0, k.ROBOT: 0, k.BUCKET: 0, k.WALL: 0}
    for _ in range(1500):
        n, m = int(rng.integers(1, 40)), int(rng.integers(0, 40))
        rc = rng.uniform((0, 0), (width, height), (n, 2))
        bc = rng.uniform((0, 0), (width, height), (m, 2))
        rr, br = rng.uniform(3, 5, n), rng.uniform(3, 5, m)
        robot = int(rng.integers(n))
        heading = rng.uniform(-4, 4)
        carried = int(rng.integers(-1, m)) if m else -1
        half_angle = math.pi / 4 + 0.5 if rng.random() < 0.5 else rng.uniform(0, math.pi)
        lookahead = 12.0 if rng.random() < 0.5 else rng.uniform(0, 30)
        walls, robots, buckets = (bool(b) for b in rng.integers(0, 2, 3))
        query = k.ConeQuery(
            robot,
            heading,
            carried,
            half_angle=half_angle,
            lookahead=lookahead,
            walls=walls,
            robot_interaction=robots,
            bucket_interaction=buckets,
        )
        got = k.nearest_in_cone(k.Discs(rc, rr), k.Discs(bc, br), k.MapRect(width, height), query)
        want = brute_cone(
            rc, bc, width, height, robot, heading, carried, half_angle, lookahead, walls, robots, buckets
        )
        assert got[:2] == want[:2]
        assert got[2] == pytest.approx(want[2], rel=1e-12)
        hits[got[0]] += 1
    assert min(hits.values()) > 50  # every outcome was exercised


def test_nearest_in_cone_hand_case():
    rc = np.array([[50.0, 50.0], [60.0, 50.0], [50.0, 59.0], [45.0, 50.0]])
    robots = k.Discs(rc, np.full(4, 4.0))
    buckets = k.Discs(np.array([[50.0, 50.0], [55.0, 51.0]]), np.full(2, 4.0))

    def nearest(query: k.ConeQuery) -> tuple[int, int, float]:
        return k.nearest_in_cone(robots, buckets, MAP, query)

    # Heading east: robot 1 (10 away, bearing 0) is in the cone, robot 2 (bearing 90 deg) and 3 (behind) not.
    assert nearest(k.ConeQuery(0, 0.0)) == (k.ROBOT, 1, 10.0)
    # Heading north: robot 2 at 9.
    assert nearest(k.ConeQuery(0, math.pi / 2)) == (k.ROBOT, 2, 9.0)
    # Carrying bucket 0, bucket 1 is nearer than robot 1; the own bucket is never an obstacle.
    kind, index, distance = nearest(k.ConeQuery(0, 0.0, carried_bucket=0))
    assert (kind, index) == (k.BUCKET, 1)
    assert distance == pytest.approx(math.hypot(5, 1))
    # Not carrying: buckets do not count.
    assert nearest(k.ConeQuery(0, 0.0, robot_interaction=False))[0] == k.NONE


# ------------------------------------------------------------------ time to collision


@pytest.mark.parametrize(
    ("p1", "v1", "r1", "p2", "v2", "r2", "horizon", "expected"),
    [
        ((0, 0), (1, 0), 1, (10, 0), (-1, 0), 1, 100, 4.0),  # head-on: gap 8 closing at 2
        ((0, 0), (1, 0), 1, (10, 0), (-1, 0), 1, 4.0, 4.0),  # exactly at the horizon
        ((0, 0), (1, 0), 1, (10, 0), (-1, 0), 1, 3.9, math.inf),  # just beyond it
        ((0, 0), (0, 0), 1, (10, 0), (-2, 0), 1, 100, 4.0),  # one standing
        ((0, 0), (1, 0), 1, (10, 0), (1, 0), 1, 100, math.inf),  # same velocity
        ((0, 0), (-1, 0), 1, (10, 0), (1, 0), 1, 100, math.inf),  # separating
        ((0, 0), (1, 0), 1, (10, 3), (-1, 0), 1, 100, math.inf),  # passes 3 apart, reach 2
        ((0, 0), (1, 0), 1, (10, 2), (-1, 0), 1, 100, 5.0),  # grazes: touching counts
        ((0, 0), (0, 0), 1, (2, -10), (0, 2), 2, 100, (10 - math.sqrt(5)) / 2),  # 4 + (2t - 10)^2 = 9
        ((0, 0), (5, 5), 4, (7, 0), (0, 0), 4, 100, 0.0),  # already overlapping
        ((0, 0), (0, 0), 4, (8, 0), (0, 0), 4, 100, 0.0),  # touching
        ((0, 0), (0, 0), 0, (3, 4), (-3, -4), 0, 100, 1.0),  # points
    ],
)
def test_time_to_collision_hand_cases(p1, v1, r1, p2, v2, r2, horizon, expected):
    a, b = k.MovingDisc(p1, v1, r1), k.MovingDisc(p2, v2, r2)
    got = k.time_to_collision(a, b, horizon)
    if math.isinf(expected):
        assert math.isinf(got) and got > 0
    else:
        assert got == pytest.approx(expected, rel=1e-12, abs=1e-12)
    # Symmetric in the two discs.
    assert k.time_to_collision(b, a, horizon) == pytest.approx(got, rel=1e-12, abs=1e-12)


# ------------------------------------------------------------------ best evade


def angle_between(a: float, b: float) -> float:
    return abs(wrap(a - b))


def test_best_evade_single_neighbour_points_straight_away(rng):
    for _ in range(200):
        theta = rng.uniform(-math.pi, math.pi)
        distance = rng.uniform(1.0, 15.0)
        heading = rng.uniform(-math.pi, math.pi)
        x, y = 100.0, 150.0  # more than 12 from every wall
        centre = np.array([[x + distance * math.cos(theta), y + distance * math.sin(theta)]])
        got = k.best_evade_heading(k.Discs(centre, np.array([4.0])), MAP, k.BestEvadeQuery((x, y), heading))
        assert angle_between(got, theta + math.pi) < 1e-9


def test_best_evade_without_neighbours_keeps_the_heading():
    none = k.Discs(np.zeros((0, 2)), np.zeros(0))
    assert k.best_evade_heading(none, MAP, k.BestEvadeQuery((100, 150), 0.7)) == 0.7


def test_best_evade_two_neighbours_take_the_wider_gap():
    # Neighbours at bearings 0 and 90 degrees: the wide gap (270 deg) is bisected at 225 deg.
    centres = np.array([[106.0, 150.0], [100.0, 156.0]])
    got = k.best_evade_heading(k.Discs(centres, np.full(2, 4.0)), MAP, k.BestEvadeQuery((100, 150), 0.0))
    assert angle_between(got, math.radians(225)) < 1e-9


def test_fleet_best_evade_agrees_with_the_free_function():
    params = k.FleetParams()
    centres = np.array([[100.0, 150.0], [109.0, 154.5], [200.0 - 4.0, 10.0]])
    fleet = k.Fleet(params, k.Discs(centres, np.full(3, 4.0)), k.Discs(np.zeros((0, 2)), np.zeros(0)))
    got = fleet.best_evade_heading(0)
    want = k.best_evade_heading(
        k.Discs(centres[1:2], np.full(1, 4.0)), MAP, k.BestEvadeQuery((100, 150), 0.0)
    )
    assert got == pytest.approx(want, abs=1e-12)
    assert angle_between(got, math.atan2(-4.5, -9.0)) < 1e-9
