"""Fleet stepper through the bindings: hand-computed kinematics and the invariants of a short busy run."""

import math

import numpy as np
import pytest

from ei_framework import _kernel as k

DT = 1 / 60
R = 4.0


def fleet_of(robots, buckets=(), **overrides):
    params = k.FleetParams()
    for name, value in overrides.items():
        setattr(params, name, value)
    rc = np.asarray(robots, dtype=float).reshape(-1, 2)
    bc = np.asarray(buckets, dtype=float).reshape(-1, 2)
    return k.Fleet(params, k.Discs(rc, np.full(len(rc), R)), k.Discs(bc, np.full(len(bc), R)))


def test_drive_from_rest_matches_the_euler_sum():
    fleet = fleet_of([[20.0, 150.0]])
    fleet.drive(0, 0.0, 50.0, 10.0)
    x = 20.0
    for step in range(1, 47):
        assert fleet.advance(step * DT) is None
        # Robots move, then act: the drive acts at the end of step 1 (no move yet), so step s makes move
        # s - 1, at speed min(50, 100 dt (s - 1)).
        speed = min(50.0, 100.0 * DT * (step - 1))
        x += speed * DT
        assert fleet.velocities[0, 0] == pytest.approx(speed, abs=1e-9)
        assert fleet.positions[0, 0] == pytest.approx(x, abs=1e-9)
    # 45 moves: full speed after 30 (0.5 s) and 465/36 map units, the continuous 12.5 plus half a step at
    # 50, then 15 at full speed.
    assert x == pytest.approx(20.0 + 465 / 36 + 15 * 50 * DT)


def test_wall_rejection_from_python():
    fleet = fleet_of([[190.0, 150.0]])
    fleet.drive(0, 0.0, 50.0, 10.0)
    assert fleet.advance(22 * DT) is None
    # The drive acts at the end of step 1, so move m is made in step m + 1. Move 21 (step 22) would put the
    # disc past x = 200: rejected, frozen for 0.5 s from the end of that step, counted under 'wall'.
    assert fleet.positions[0, 0] == pytest.approx(190.0 + 20 * 21 / 72)
    assert np.all(fleet.velocities[0] == 0.0)
    assert fleet.frozen_until[0] == pytest.approx(22 * DT + 0.5)
    assert fleet.collisions[0].tolist() == [0, 0, 1]
    log = fleet.drain_log()
    assert log[["robot", "kind", "other_kind", "other"]].tolist() == [(0, k.COLLIDED, k.WALL, k.EAST)]
    assert log["time"].tolist() == pytest.approx([22 * DT])


def test_a_carried_bucket_wider_than_its_robot_meets_the_wall_first():
    bucket_radius = 6.0
    at = np.array([[185.0, 150.0]])
    fleet = k.Fleet(k.FleetParams(), k.Discs(at, np.array([R])), k.Discs(at, np.array([bucket_radius])))
    assert fleet.pickup(0, 0, 0.5)
    fleet.drive(0, 0.0, 50.0, 10.0)
    assert fleet.advance(2.0) is None
    collisions = fleet.drain_log()
    collisions = collisions[collisions["kind"] == k.COLLIDED]
    assert len(collisions) > 0
    assert {(int(e["other_kind"]), int(e["other"])) for e in collisions} == {(k.WALL, k.EAST)}
    # The bucket's disc stopped at the wall while the robot's own was still clear of it.
    x = fleet.positions[0, 0]
    assert x + bucket_radius <= 200.0 < x + bucket_radius + 50.0 * DT
    assert x + R < 200.0


def test_head_on_move_to_raises_conflicts_for_both():
    fleet = fleet_of([[100.0, 100.0], [100.0, 180.0]])
    fleet.move_to(0, 100.0, 180.0)
    fleet.move_to(1, 100.0, 100.0)
    seen = set()
    for _ in range(10):
        event = fleet.advance(10.0)
        assert event is not None and event[2] == k.CONFLICT
        _, robot, _, other_kind, other = event
        assert (other_kind, other) == (k.ROBOT, 1 - robot)
        seen.add(robot)
        fleet.begin_hold(robot, 5.0)
        if seen == {0, 1}:
            break
    assert seen == {0, 1}


def test_goal_off_the_map_raises_blocked_after_the_stuck_time():
    fleet = fleet_of([[100.0, 100.0]])
    fleet.move_to(0, 250.0, 100.0)
    event = fleet.advance(5.0)
    assert event is not None
    assert event[2] == k.BLOCKED
    # The move is evaluated at the end of each step at speed 0: the 4th evaluation exceeds the 3 allowed.
    assert event[0] == pytest.approx(4 * DT)


def test_carrier_under_a_bucket_set_down_on_its_own_is_rejected_every_step_until_it_is_free():
    # GoThru: two carriers whose buckets overlap, which carried buckets may. Robot 1 sets its bucket down,
    # so robot 0 now stands with its bucket on a stored one. The reference validates every move, also the
    # zero move of a robot at rest, so robot 0 never acts: no conflict with the bucket 5 units ahead, no
    # stuck rule, only a bucket collision each time its penalty ends (moves 1, 31, 61, ... at dt = 1/60).
    fleet = fleet_of([[50.0, 50.0], [55.0, 50.0]], [[50.0, 50.0], [55.0, 50.0]], robot_interaction=False)
    assert fleet.pickup(0, 0, 2.5) and fleet.pickup(1, 1, 2.5)
    assert fleet.setdown(1)
    fleet.move_to(0, 50.0, 150.0)
    assert fleet.advance(160 * DT) is None
    log = fleet.drain_log()
    assert log[["robot", "kind", "other_kind", "other"]].tolist() == [(0, k.COLLIDED, k.BUCKET, 1)] * 6
    assert log["time"].tolist() == pytest.approx([m * DT for m in (1, 31, 61, 91, 121, 151)])
    assert fleet.positions[0].tolist() == [50.0, 50.0]
    assert fleet.headings[0] == 0.0  # it never acted: an act would have turned it to the goal
    assert fleet.collisions[0].tolist() == [0, 6, 0]
    # Once the stored bucket is elsewhere the robot stands legally again. Its penalty ends at step 181, where
    # it acts at rest and wanting no speed yet turns north, sets off at step 182 and moves from step 183:
    # 18 accelerating moves by step 200, 100 DT^2 (1 + ... + 18) in all.
    fleet.place_bucket(1, 150.0, 150.0)
    assert fleet.advance(200 * DT) is None
    assert fleet.collisions[0].tolist() == [0, 6, 0]
    assert fleet.headings[0] == pytest.approx(math.pi / 2)
    assert fleet.positions[0, 1] == pytest.approx(50.0 + 100 * DT * DT * 171)


def test_trapped_carrier_is_freed_when_another_robot_picks_the_stored_bucket_up():
    # The same trap, ended as it ends in the reference's GoThru runs (greedy-world.md, the fidelity result):
    # a third robot, empty and at rest 1 unit from the stored bucket, lifts it. A carried bucket is tested
    # only against stored ones, so robot 0 stands legally again: rejected at moves 1, 31, 61 and 91, its
    # penalty ends at step 121, where it acts at rest and turns north; it sets off at step 122 and moves
    # from step 123: 18 accelerating moves by step 140, 100 DT^2 (1 + ... + 18) in all.
    robots, buckets = [[50.0, 50.0], [55.0, 50.0], [56.0, 50.0]], [[50.0, 50.0], [55.0, 50.0]]
    fleet = fleet_of(robots, buckets, robot_interaction=False)
    assert fleet.pickup(0, 0, 2.5) and fleet.pickup(1, 1, 2.5)
    assert fleet.setdown(1)
    fleet.move_to(0, 50.0, 150.0)
    assert fleet.advance(100 * DT) is None
    assert fleet.collisions[0].tolist() == [0, 4, 0]
    assert fleet.positions[0].tolist() == [50.0, 50.0]
    assert fleet.pickup(2, 1, 2.5)  # the empty robot snaps onto the stored bucket: nothing tests it there
    assert fleet.positions[2].tolist() == [55.0, 50.0]
    assert fleet.advance(140 * DT) is None
    assert fleet.collisions[0].tolist() == [0, 4, 0]
    assert fleet.headings[0] == pytest.approx(math.pi / 2)
    assert fleet.positions[0, 1] == pytest.approx(50.0 + 100 * DT * DT * 171)


# ------------------------------------------------------------------ a short busy run


def reissue(fleet, robot, rng, width, height):
    r = rng.random()
    if r < 0.85:
        fleet.move_to(robot, *rng.uniform((R, R), (width - R, height - R)))
    elif r < 0.95:
        fleet.drive(robot, rng.uniform(0, 2 * math.pi), rng.uniform(0, 50), rng.uniform(0, 1.5))
    else:
        fleet.hold(robot, rng.uniform(0, 0.5))


@pytest.mark.parametrize("gothru", [False, True])
def test_short_run_invariants(rng, place, gothru):
    width, height, n, m, carriers = 200.0, 300.0, 40, 68, 10
    buckets = place(rng, m, width, height, R, 2 * R + 0.5)
    robots = np.vstack([buckets[:carriers], place(rng, n - carriers, width, height, R, 2 * R + 0.5)])
    # The free robots were placed apart from each other only; keep those clear of the carriers as well.
    d = np.hypot(*(robots[carriers:, None, :] - robots[None, :carriers, :]).transpose(2, 0, 1))
    robots = np.vstack([robots[:carriers], robots[carriers:][np.all(d > 2 * R + 0.5, axis=1)]])
    n = len(robots)
    stop = (1 << k.ARRIVED) | (1 << k.COMMAND_DONE) | (1 << k.COLLIDED)
    fleet = fleet_of(robots, buckets, seed=4, stop_mask=stop, robot_interaction=not gothru)
    for i in range(carriers):
        assert fleet.pickup(i, i, 2.5)
    fleet.set_reflex(-1, k.CONFLICT, k.Reflex(k.REFLEX_EVADE, 0.25))
    fleet.set_reflex(-1, k.BLOCKED, k.Reflex(k.REFLEX_EVADE, 0.0))
    for i in range(n):
        reissue(fleet, i, rng, width, height)

    params = fleet.params
    a_dt = params.max_accel * params.dt
    stored_at = fleet.bucket_positions.copy()
    offsets = fleet.bucket_positions[:carriers] - fleet.positions[:carriers]
    logs = []
    moving = 0
    travelled = np.zeros(n)
    overlaps = 0
    prev_pos, prev_vel = fleet.positions.copy(), fleet.velocities.copy()
    for step in range(1500):
        until = fleet.time + params.dt
        frozen = fleet.frozen_until > fleet.time + 1e-9
        collided = np.zeros(n, dtype=bool)
        while (event := fleet.advance(until)) is not None:
            if event[2] == k.COLLIDED:
                collided[event[1]] = True
            else:
                reissue(fleet, event[1], rng, width, height)
        logs.append(fleet.drain_log())
        assert fleet.steps_taken == step + 1

        pos, vel = fleet.positions, fleet.velocities
        assert np.all(pos >= R) and np.all(pos[:, 0] <= width - R) and np.all(pos[:, 1] <= height - R)
        assert np.all(np.hypot(vel[:, 0], vel[:, 1]) <= params.max_speed + 1e-9)
        dp, dv = pos - prev_pos, vel - prev_vel
        assert np.all(dp[frozen] == 0.0)
        assert np.all(dp[collided] == 0.0) and np.all(vel[collided] == 0.0)
        free = ~frozen & ~collided
        assert np.all(np.hypot(dv[free, 0], dv[free, 1]) <= a_dt + 1e-9)
        np.testing.assert_allclose(dp[free], vel[free] * params.dt, atol=1e-9, rtol=0)
        travelled += np.hypot(dp[:, 0], dp[:, 1])
        moving += int(np.count_nonzero(np.any(vel[free] != 0.0, axis=1)))
        gap = np.hypot(*(pos[:, None, :] - pos[None, :, :]).transpose(2, 0, 1))
        np.fill_diagonal(gap, np.inf)
        if gothru:
            overlaps += int(np.count_nonzero(gap <= 2 * R))
        else:
            assert np.all(gap > 2 * R)
        carriers_of = fleet.bucket_carriers
        carried = np.nonzero(carriers_of >= 0)[0]
        np.testing.assert_array_equal(fleet.bucket_positions[carriers_of < 0], stored_at[carriers_of < 0])
        np.testing.assert_allclose(
            fleet.bucket_positions[carried],
            pos[carriers_of[carried]] + offsets[carriers_of[carried]],
            atol=1e-9,
        )
        bp = fleet.bucket_positions
        gap = np.hypot(*(bp[carried, None, :] - bp[None, :, :]).transpose(2, 0, 1))
        gap[np.arange(len(carried)), carried] = np.inf
        # Under GoThru a carried bucket rides with its robot through the other carried buckets, but never
        # through a stored one (reference section 11).
        if gothru:
            gap[:, carried] = np.inf
        assert np.all(gap > 2 * R)
        prev_pos, prev_vel = pos.copy(), vel.copy()

    log = np.concatenate(logs)
    hits = log[log["kind"] == k.COLLIDED]
    from_log = np.zeros((n, 3), dtype=np.int64)
    cause = {k.ROBOT: 0, k.BUCKET: 1, k.WALL: 2}
    for robot, other_kind in zip(hits["robot"], hits["other_kind"], strict=True):
        from_log[robot, cause[int(other_kind)]] += 1
    np.testing.assert_array_equal(from_log, fleet.collisions)
    if gothru:
        # Robots neither block nor see each other, so they do overlap.
        assert fleet.collisions[:, 0].sum() == 0
        assert not np.any((log["kind"] == k.CONFLICT) & (log["other_kind"] == k.ROBOT))
        assert overlaps > 0
    else:
        assert np.count_nonzero(log["kind"] == k.CONFLICT) > 50
    assert moving > 1500 * n // 4
    np.testing.assert_allclose(fleet.distance_travelled, travelled, rtol=1e-9, atol=1e-9)
