"""Binding contract of ei_framework._kernel: argument checking, array views, the event log."""

import gc
import math

import numpy as np
import pytest

from ei_framework import _kernel as k

W, H = 200.0, 300.0
CENTRES = np.array([[10.0, 10.0], [50.0, 50.0], [70.0, 50.0]])
RADII = np.full(3, 4.0)
NO_CENTRES = np.zeros((0, 2))
NO_RADII = np.zeros(0)
MAP = k.MapRect(W, H)
DISCS = k.Discs(CENTRES, RADII)
NO_DISCS = k.Discs(NO_CENTRES, NO_RADII)


def make_fleet(**overrides):
    params = k.FleetParams()
    for name, value in overrides.items():
        setattr(params, name, value)
    buckets = np.array([[100.0, 100.0], [150.0, 200.0]])
    return k.Fleet(params, k.Discs(CENTRES, RADII), k.Discs(buckets, np.full(2, 4.0)))


# ------------------------------------------------------------------ bad arrays

BAD_CENTRES = {
    "int": CENTRES.astype(np.int64),
    "float32": CENTRES.astype(np.float32),
    "one column": CENTRES[:, :1].copy(),
    "three columns": np.zeros((3, 3)),
    "flat": CENTRES.ravel(),
    "3-d": CENTRES[None],
    "nan": np.array([[1.0, np.nan]]),
    "inf": np.array([[np.inf, 1.0]]),
    "list": [[1.0, 2.0]],
}
BAD_RADII = {
    "int": np.full(3, 4, dtype=np.int32),
    "float32": np.full(3, 4.0, dtype=np.float32),
    "2-d": np.full((3, 1), 4.0),
    "wrong length": np.full(2, 4.0),
    "negative": np.array([4.0, -1.0, 4.0]),
    "nan": np.array([4.0, np.nan, 4.0]),
    "inf": np.array([4.0, np.inf, 4.0]),
}


def radii_for(centres):
    rows = centres.shape[0] if isinstance(centres, np.ndarray) and centres.ndim == 2 else 1
    return np.full(rows, 1.0)


@pytest.mark.parametrize("case", BAD_CENTRES)
def test_discs_reject_bad_centres(case):
    centres = BAD_CENTRES[case]
    with pytest.raises(ValueError, match="centres"):
        k.Discs(centres, radii_for(centres))


@pytest.mark.parametrize("case", BAD_RADII)
def test_discs_reject_bad_radii(case):
    with pytest.raises(ValueError, match="radii"):
        k.Discs(CENTRES, BAD_RADII[case])


@pytest.mark.parametrize(
    ("width", "height", "gap", "named"),
    [
        (0.0, H, 4.0, "width"),
        (-5.0, H, 4.0, "width"),
        (math.nan, H, 4.0, "width"),
        (W, 0.0, 4.0, "height"),
        (W, math.inf, 4.0, "height"),
        (W, H, -1.0, "gap"),
        (W, H, math.nan, "gap"),
        (W, H, math.inf, "gap"),
    ],
)
def test_pairs_within_rejects_bad_scalars(width, height, gap, named):
    with pytest.raises(ValueError, match=named):
        k.pairs_within(k.Discs(CENTRES, RADII), k.MapRect(width, height), gap)


def test_fleet_takes_discs_not_loose_arrays():
    with pytest.raises(TypeError):
        k.Fleet(k.FleetParams(), CENTRES, RADII, NO_CENTRES, NO_RADII)
    fleet = k.Fleet(k.FleetParams(), DISCS, NO_DISCS)
    np.testing.assert_array_equal(fleet.positions, CENTRES)
    np.testing.assert_array_equal(fleet.robot_radii, RADII)


def test_fleet_rejects_zero_radius_and_discs_outside_the_map():
    with pytest.raises(ValueError, match="robot_radii"):
        k.Fleet(k.FleetParams(), k.Discs(CENTRES, np.array([4.0, 0.0, 4.0])), NO_DISCS)
    with pytest.raises(ValueError, match="robot_centres"):
        k.Fleet(k.FleetParams(), k.Discs(np.array([[3.0, 100.0]]), np.array([4.0])), NO_DISCS)
    with pytest.raises(ValueError, match="bucket_centres"):
        k.Fleet(k.FleetParams(), NO_DISCS, k.Discs(np.array([[100.0, 298.0]]), np.array([4.0])))


@pytest.mark.parametrize(
    ("field", "value"),
    [
        ("width", 0.0),
        ("height", -1.0),
        ("width", math.nan),
        ("dt", 0.0),
        ("dt", math.inf),
        ("max_speed", 0.0),
        ("max_accel", -1.0),
        ("collision_penalty", -0.5),
        ("arrival_tolerance", 0.0),
        ("cone_half_angle", 4.0),
        ("cone_lookahead", -1.0),
        ("evade_radius", 0.0),
        ("evade_wait_probability", 1.5),
        ("evade_exit_probability", 0.0),
        ("reference_dt", 0.0),
        ("conflict_commit", -0.1),
        ("conflict_commit", math.inf),
        ("stuck_evaluations", -1),
        ("stop_mask", 1 << 6),
    ],
)
def test_fleet_rejects_bad_params(field, value):
    params = k.FleetParams()
    setattr(params, field, value)
    with pytest.raises(ValueError, match=field):
        k.Fleet(params, DISCS, NO_DISCS)


def test_commands_reject_bad_arguments():
    fleet = make_fleet()
    with pytest.raises(ValueError, match="robot index"):
        fleet.move_to(3, 1.0, 1.0)
    with pytest.raises(ValueError, match="robot index"):
        fleet.drive(-2, 0.0, 1.0, 1.0)
    with pytest.raises(ValueError, match="goal"):
        fleet.move_to(0, math.nan, 1.0)
    with pytest.raises(ValueError, match="speed"):
        fleet.drive(0, 0.0, -1.0, 1.0)
    with pytest.raises(ValueError, match="heading"):
        fleet.drive(0, math.inf, 1.0, 1.0)
    with pytest.raises(ValueError, match="duration"):
        fleet.hold(0, math.nan)
    with pytest.raises(ValueError, match="bucket index"):
        fleet.pickup(0, 5, 2.5)
    with pytest.raises(ValueError, match="reach"):
        fleet.pickup(0, 0, -1.0)
    with pytest.raises(ValueError, match="trigger"):
        fleet.set_reflex(0, k.ARRIVED, k.Reflex(k.REFLEX_EVADE, 0.25))
    with pytest.raises(ValueError, match="trigger"):
        fleet.set_reflex(0, 1000, k.Reflex(k.REFLEX_EVADE, 0.25))  # not even an event kind
    with pytest.raises(TypeError):
        fleet.set_reflex(0, k.CONFLICT, k.REFLEX_HOLD, 0.5)  # loose numbers are no reflex
    with pytest.raises(ValueError, match="until"):
        fleet.advance(math.nan)
    with pytest.raises(ValueError, match="commit"):
        fleet.begin_evade(0, math.inf)
    with pytest.raises(ValueError, match="bucket"):
        fleet.place_bucket(0, 1.0, 1.0)  # outside the map
    with pytest.raises(TypeError):
        fleet.move_to("zero", 1.0, 1.0)


def test_functions_reject_bad_scalars():
    disc = k.MovingDisc((0, 0), (1, 0), 1.0)
    with pytest.raises(ValueError, match="radius"):
        k.MovingDisc((0, 0), (1, 0), -1.0)
    with pytest.raises(ValueError, match="horizon"):
        k.time_to_collision(disc, disc, -1.0)
    with pytest.raises(ValueError, match="position"):
        k.MovingDisc((math.nan, 0), (1, 0), 1.0)
    with pytest.raises(ValueError, match="velocity"):
        k.MovingDisc((0, 0), (math.inf, 0), 1.0)
    with pytest.raises(ValueError, match="radius"):
        k.BestEvadeQuery((10, 10), 0.0, radius=-1.0)
    with pytest.raises(ValueError, match="heading"):
        k.BestEvadeQuery((10, 10), math.nan)
    with pytest.raises(ValueError, match="robot"):
        k.nearest_in_cone(DISCS, NO_DISCS, MAP, k.ConeQuery(7, 0.0))
    with pytest.raises(ValueError, match="carried_bucket"):
        k.nearest_in_cone(DISCS, NO_DISCS, MAP, k.ConeQuery(0, 0.0, carried_bucket=0))
    with pytest.raises(ValueError, match="heading"):
        k.ConeQuery(0, math.nan)
    with pytest.raises(ValueError, match="lookahead"):
        k.ConeQuery(0, 0.0, lookahead=-1.0)
    with pytest.raises(ValueError, match="half_angle"):
        k.ConeQuery(0, 0.0, half_angle=math.inf)
    with pytest.raises(ValueError, match="radius"):
        k.NeighbourQuery((1.0, 1.0), -2.0, 1.0)
    with pytest.raises(ValueError, match="gap"):
        k.NeighbourQuery((1.0, 1.0), 2.0, math.nan)
    with pytest.raises(ValueError, match="centre"):
        k.NeighbourQuery((1.0, math.inf), 2.0, 1.0)
    with pytest.raises(ValueError, match="velocities"):
        k.MovingDiscs(CENTRES, np.zeros((2, 2)), RADII)
    with pytest.raises(ValueError, match="radius"):
        k.DynamicWindowRobot((50, 50), (0, 0), -4.0, (100, 100))
    with pytest.raises(ValueError, match="goal"):
        k.DynamicWindowRobot((50, 50), (0, 0), 4.0, (math.inf, 100))
    with pytest.raises(ValueError, match="width"):
        k.MapRect(-1.0, H)
    with pytest.raises(ValueError, match="horizon"):
        k.DynamicWindowParams(horizon=0.0)


# ------------------------------------------------------------------ accepted edge cases


def test_non_contiguous_inputs_give_the_same_answer():
    rng = np.random.default_rng(1)
    centres = rng.uniform((0, 0), (W, H), (300, 2))
    radii = rng.uniform(3, 5, 300)
    expected = k.pairs_within(k.Discs(centres, radii), MAP, 4.0)
    assert expected.shape[0] > 0
    np.testing.assert_array_equal(
        k.pairs_within(k.Discs(np.asfortranarray(centres), radii), MAP, 4.0), expected
    )
    wide = np.zeros((300, 4))
    wide[:, ::2] = centres
    strided_radii = np.repeat(radii, 2)[::2]
    np.testing.assert_array_equal(k.pairs_within(k.Discs(wide[:, ::2], strided_radii), MAP, 4.0), expected)


def test_discs_own_their_values():
    centres, radii = CENTRES.copy(), RADII.copy()
    discs = k.Discs(centres, radii)
    expected = k.pairs_within(discs, MAP, 20.0)
    centres[:] = np.nan  # a later write to the caller's arrays cannot reach the checked copy
    radii[:] = -1.0
    np.testing.assert_array_equal(k.pairs_within(discs, MAP, 20.0), expected)
    assert len(discs) == 3


def test_empty_and_single_inputs():
    assert k.pairs_within(NO_DISCS, MAP, 4.0).shape == (0, 2)
    assert k.pairs_within(k.Discs(CENTRES[:1], RADII[:1]), MAP, 4.0).shape == (0, 2)
    assert k.neighbours_of(NO_DISCS, MAP, k.NeighbourQuery((1.0, 1.0), 1.0, 1.0)).shape == (0,)
    fleet = k.Fleet(k.FleetParams(), NO_DISCS, NO_DISCS)
    assert fleet.advance(1.0) is None
    assert fleet.positions.shape == (0, 2)
    assert fleet.collisions.shape == (0, 3)
    assert fleet.drain_log().shape == (0,)
    assert fleet.steps_taken == 60


# ------------------------------------------------------------------ state views

VIEWS = {
    "positions": (np.float64, (3, 2)),
    "velocities": (np.float64, (3, 2)),
    "headings": (np.float64, (3,)),
    "target_speeds": (np.float64, (3,)),
    "goals": (np.float64, (3, 2)),
    "frozen_until": (np.float64, (3,)),
    "distance_travelled": (np.float64, (3,)),
    "last_conflict_time": (np.float64, (3,)),
    "last_resume_time": (np.float64, (3,)),
    "collisions": (np.int64, (3, 3)),
    "carrying": (np.int32, (3,)),
    "task_kinds": (np.int8, (3,)),
    "manoeuvre_kinds": (np.int8, (3,)),
    "bucket_positions": (np.float64, (2, 2)),
    "bucket_carriers": (np.int32, (2,)),
}


@pytest.mark.parametrize("name", VIEWS)
def test_state_properties_are_read_only_shared_views(name):
    fleet = make_fleet()
    dtype, shape = VIEWS[name]
    first, second = getattr(fleet, name), getattr(fleet, name)
    assert first.dtype == dtype
    assert first.shape == shape
    assert np.shares_memory(first, second)
    assert not first.flags.writeable
    with pytest.raises(ValueError, match="read-only"):
        first[0] = 1
    with pytest.raises(ValueError):
        first.flags.writeable = True


def test_views_follow_the_fleet_and_keep_it_alive():
    fleet = make_fleet()
    positions = fleet.positions
    start = positions.copy()
    fleet.drive(0, 0.0, 50.0, 10.0)
    assert fleet.advance(1.0) is None
    assert positions[0, 0] > start[0, 0] + 30.0  # the same memory, updated by the kernel
    np.testing.assert_array_equal(positions, fleet.positions)
    del fleet
    gc.collect()
    assert positions[0, 0] > start[0, 0] + 30.0  # still readable: the view holds the fleet


def test_interval_books_belong_to_the_fleet_and_keep_it_alive():
    fleet = make_fleet()
    books = fleet.interval_books
    assert books.robot_count == 3 and books.total_decisions == 0 and not books.keep_episodes
    conflicts = books.conflicts
    assert conflicts.dtype == np.int64 and conflicts.shape == (3,) and not conflicts.flags.writeable
    np.testing.assert_array_equal(books.passive_seconds(2.5), 2.5)  # the run's start counts as a resume
    del fleet
    gc.collect()
    assert books.active_seconds(1.0).shape == (3,)  # still readable: the books hold the fleet


def test_interval_books_check_what_they_are_given():
    books = k.IntervalBooks(2)
    with pytest.raises(ValueError, match="kind must be an event kind"):
        books.record(1.0, 0, 6)
    with pytest.raises(ValueError, match="other_kind must be one of"):
        books.record(1.0, 0, k.CONFLICT, 4)
    with pytest.raises(ValueError, match="robot out of range"):
        books.record(1.0, 2, k.CONFLICT)
    with pytest.raises(ValueError, match="time must be finite"):
        books.record(float("nan"), 0, k.CONFLICT)
    with pytest.raises(ValueError, match="robots must be >= 0"):
        k.IntervalBooks(-1)
    books.record(1.0, 0, k.MANOEUVRE_DONE)
    assert "no decision started" in books.fault
    with pytest.raises(RuntimeError, match="do not alternate: robot 0: a manoeuvre ended at 1 s"):
        books.drain_episodes(1.0)


def test_initial_state():
    fleet = make_fleet()
    np.testing.assert_array_equal(fleet.positions, CENTRES)
    np.testing.assert_array_equal(fleet.goals, CENTRES)
    assert np.all(fleet.velocities == 0.0)
    assert np.all(fleet.headings == 0.0)
    assert np.all(fleet.carrying == -1)
    assert np.all(fleet.bucket_carriers == -1)
    assert np.all(fleet.task_kinds == k.TASK_IDLE)
    assert np.all(fleet.manoeuvre_kinds == k.MANOEUVRE_NONE)
    assert np.all(np.isneginf(fleet.last_conflict_time))
    assert np.all(np.isneginf(fleet.last_resume_time))
    assert fleet.robot_count == 3
    assert fleet.bucket_count == 2
    assert fleet.time == 0.0
    assert fleet.steps_taken == 0


def test_params_defaults_are_the_reference_constants():
    p = k.FleetParams()
    assert (p.width, p.height) == (200.0, 300.0)
    assert p.dt == pytest.approx(1 / 60)
    assert (p.max_speed, p.max_accel, p.collision_penalty) == (50.0, 100.0, 0.5)
    assert p.arrival_tolerance == pytest.approx(2.5 / 3)
    assert p.cone_half_angle == pytest.approx(math.pi / 4 + 0.5)
    assert p.cone_lookahead == 12.0
    assert p.evade_radius == 12.0
    assert (p.evade_wait_probability, p.evade_exit_probability) == (0.7, 0.5)
    assert p.stuck_evaluations == 3
    assert (p.min_step, p.max_step) == (pytest.approx(1 / 60), 0.144)
    assert p.robot_interaction and p.bucket_interaction
    assert p.stop_mask == (1 << k.ARRIVED) | (1 << k.COMMAND_DONE) | (1 << k.CONFLICT) | (1 << k.BLOCKED)


def test_constants_are_distinct():
    events = [k.ARRIVED, k.COMMAND_DONE, k.CONFLICT, k.BLOCKED, k.MANOEUVRE_DONE, k.COLLIDED]
    assert sorted(events) == list(range(6))
    assert sorted([k.NONE, k.ROBOT, k.BUCKET, k.WALL]) == list(range(4))
    assert sorted([k.WEST, k.EAST, k.SOUTH, k.NORTH]) == list(range(4))
    reflexes = [
        k.REFLEX_ASK,
        k.REFLEX_EVADE,
        k.REFLEX_DRIVE_RELATIVE,
        k.REFLEX_DRIVE_ABSOLUTE,
        k.REFLEX_DRIVE_BEST_EVADE,
        k.REFLEX_HOLD,
        k.REFLEX_PROCEED,
        k.REFLEX_AGGRESSION,
    ]
    assert reflexes == list(range(8))


# ------------------------------------------------------------------ event log


def test_drain_log_returns_event_dtype_arrays_and_empties_the_log():
    fleet = make_fleet()
    log = fleet.drain_log()
    assert log.dtype == k.EVENT_DTYPE
    assert log.shape == (0,)
    assert k.EVENT_DTYPE.names == ("time", "robot", "kind", "other_kind", "other", "action")
    fleet.drive(0, math.pi, 50.0, 5.0)  # into the west wall from x = 10
    fleet.hold(1, 0.5)
    event = fleet.advance(10.0)
    assert event == pytest.approx((0.5, 1, k.COMMAND_DONE, k.NONE, -1))
    assert isinstance(event[1], int)
    log = fleet.drain_log()
    assert log.dtype == k.EVENT_DTYPE
    collided = log[log["kind"] == k.COLLIDED]
    assert len(collided) >= 1
    assert np.all(collided["robot"] == 0)
    assert np.all(collided["other_kind"] == k.WALL)
    assert np.all(collided["other"] == k.WEST)
    assert fleet.collisions[0, 2] == len(collided)
    done = log[log["kind"] == k.COMMAND_DONE]
    assert done.tolist() == [(0.5, 1, k.COMMAND_DONE, k.NONE, -1, -1)]
    assert np.all(log["action"] == -1), "only conflicts a kernel learner decided carry an action"
    assert fleet.drain_log().shape == (0,)


def test_unaligned_input_is_accepted_and_byte_swapped_input_is_rejected():
    centres = np.array([[1.0, 1.0], [2.0, 2.0], [50.0, 50.0]])
    unaligned = np.zeros(centres.nbytes + 1, dtype=np.uint8)[1:].view(np.float64).reshape(3, 2)
    unaligned[:] = centres
    assert not unaligned.flags.aligned
    np.testing.assert_array_equal(k.pairs_within(k.Discs(unaligned, np.ones(3)), MAP, 1.0), [[0, 1]])
    with pytest.raises(ValueError, match="centres"):
        k.Discs(centres.astype(">f8"), np.ones(3))
