"""Every method moves a robot the way its definition says, for exactly its duration (one-robot scenes)."""

import math

import numpy as np
import pytest

from ei_framework import _kernel as k
from tests.methods.methodkit import CENTRE, DT, angle_between, conflict, done_times, fleet_of, make_method

H = 0.3  # start heading of the robot, radians: not a multiple of 90 degrees, so directions are told apart

# (method, params, expected displacement bearing): hand-derived from each method's definition.
CASES = [
    ("repel", {"duration_ms": 200}, H + math.pi),
    ("back", {"duration_ms": 500}, H + math.pi),
    ("forward", {"duration_ms": 500}, H),
    ("left", {"duration_ms": 500}, H + math.pi / 2),
    ("right", {"duration_ms": 500}, H - math.pi / 2),
    ("north", {"duration_ms": 500}, math.pi / 2),
    ("east", {"duration_ms": 500}, 0.0),
    ("south", {"duration_ms": 500}, -math.pi / 2),
    ("west", {"duration_ms": 500}, math.pi),
    ("noise", {"duration_ms": 300, "spread_deg": 0.0}, H + math.pi),
    ("aggression", {"duration_ms": 400}, H + math.pi),  # no robot met: back away
    ("best_evade", {"duration_ms": 200}, H),  # no neighbour: the reference keeps the heading
]


@pytest.mark.parametrize("trigger", [k.CONFLICT, k.BLOCKED], ids=["conflict", "blocked"])
@pytest.mark.parametrize(("name", "params", "bearing"), CASES, ids=[c[0] for c in CASES])
def test_method_drives_its_direction_for_its_duration(name, params, bearing, trigger):
    fleet = fleet_of([CENTRE], heading=H)
    method = make_method(name, fleet, **params)
    other_kind = k.WALL if trigger == k.CONFLICT else k.NONE
    method.respond(conflict(trigger=trigger, other_kind=other_kind, other=k.EAST if other_kind else -1))
    assert fleet.manoeuvre_kinds[0] == k.MANOEUVRE_DRIVE
    duration = params["duration_ms"] / 1000
    fleet.advance(duration + 2 * DT)
    moved = fleet.positions[0] - np.asarray(CENTRE)
    assert np.hypot(*moved) > 1.0
    assert angle_between(math.atan2(moved[1], moved[0]), bearing) < 1e-9
    (done,) = done_times(fleet.drain_log())
    assert duration - 1e-9 <= done < duration + DT


def test_best_evade_turns_straight_away_from_a_single_neighbour():
    bearing = 1.0  # of the neighbour, seen from robot 0; 10 units away, inside the 12-unit gap-seeking circle
    other = (CENTRE[0] + 10 * math.cos(bearing), CENTRE[1] + 10 * math.sin(bearing))
    fleet = fleet_of([CENTRE, other], heading=H)
    make_method("best_evade", fleet, duration_ms=200).respond(conflict(other_kind=k.ROBOT, other=1))
    fleet.advance(0.2 + 2 * DT)
    moved = fleet.positions[0] - np.asarray(CENTRE)
    assert angle_between(math.atan2(moved[1], moved[0]), bearing + math.pi) < 1e-9
    assert done_times(fleet.drain_log()) == [pytest.approx(0.2, abs=DT)]


def test_noise_stays_within_its_spread_around_back_and_uses_both_sides():
    spread = math.radians(30)
    fleet = fleet_of([CENTRE], heading=H)
    method = make_method("noise", fleet, rng=np.random.default_rng(7), duration_ms=100, spread_deg=30)
    offsets = []
    for _ in range(200):
        fleet.set_heading(0, H)
        method.respond(conflict())
        offsets.append(math.remainder(float(fleet.headings[0]) - (H + math.pi), 2 * math.pi))
    offsets = np.asarray(offsets)
    assert np.all(np.abs(offsets) <= spread)
    # Uniform on +-30 deg: 200 draws reach beyond +-20 deg on both sides (each side misses with p ~ 1e-35).
    assert offsets.min() < -math.radians(20) and offsets.max() > math.radians(20)


def test_the_top_speed_is_the_worlds_max_speed():
    fleet = fleet_of([CENTRE], heading=H, max_speed=30.0)
    make_method("repel", fleet, duration_ms=1000).respond(conflict())
    fleet.advance(0.9)
    # From rest at 100 units/s^2 the robot reaches 30 units/s after 0.3 s and stays there.
    assert np.hypot(*fleet.velocities[0]) == pytest.approx(30.0)


def test_dynamic_window_heads_for_the_goal_at_the_best_reachable_speed():
    fleet = fleet_of([CENTRE])
    fleet.move_to(0, CENTRE[0], CENTRE[1] + 100)  # goal due north
    make_method("dynamic_window", fleet, duration_ms=300).respond(conflict())
    # From rest only speeds within 100 * 0.25 = 25 are reachable: 10 and 20 of the 10..50 grid. North at 20
    # scores goal 1 + clearance 1 (walls >= 96 away, capped at 24) + speed 0.5 * 20/50 = 2.2, the best.
    assert fleet.manoeuvre_kinds[0] == k.MANOEUVRE_DRIVE
    assert fleet.target_speeds[0] == pytest.approx(20.0)
    fleet.advance(0.3 + 2 * DT)
    moved = fleet.positions[0] - np.asarray(CENTRE)
    assert angle_between(math.atan2(moved[1], moved[0]), math.pi / 2) < 1e-9
    assert done_times(fleet.drain_log()) == [pytest.approx(0.3, abs=DT)]


def test_dynamic_window_holds_when_boxed_in():
    x, y = CENTRE
    fleet = fleet_of([CENTRE, (x + 8, y), (x - 8, y), (x, y + 8), (x, y - 8)])  # four touching neighbours
    fleet.move_to(0, x, y + 100)
    make_method("dynamic_window", fleet, duration_ms=250).respond(conflict(other_kind=k.ROBOT, other=3))
    assert fleet.manoeuvre_kinds[0] == k.MANOEUVRE_HOLD
    fleet.advance(0.25 + 2 * DT)
    assert fleet.positions[0].tolist() == [x, y]
    assert done_times(fleet.drain_log()) == [pytest.approx(0.25, abs=DT)]


@pytest.mark.parametrize("carrying", [False, True])
def test_dynamic_window_sees_buckets_only_while_carrying(carrying):
    x, y = CENTRE
    # Bucket 0 under the robot, bucket 1 4 units (surface gap) due north, in the way to the goal.
    fleet = fleet_of([CENTRE], buckets=[CENTRE, (x, y + 12)])
    if carrying:
        assert fleet.pickup(0, 0, 2.5)
    fleet.move_to(0, x, y + 100)
    make_method("dynamic_window", fleet, duration_ms=200).respond(conflict())
    north = angle_between(float(fleet.headings[0]), math.pi / 2) < 1e-9
    # Not carrying, robots pass under buckets: straight north. Carrying, north at 10 or 20 units/s would
    # hit bucket 1 within the 1-s horizon.
    assert north is not carrying


def test_describe_labels():
    fleet = fleet_of([CENTRE])
    labels = {
        ("repel", 200): "repel(200ms)",
        ("best_evade", 20): "best_evade(20ms)",
        ("aggression", 2000): "aggression(2000ms)",
        ("north", 500): "north(500ms)",
        ("left", 12.5): "left(12.5ms)",
        ("dynamic_window", 200): "dynamic_window(200ms)",
        ("noise", 500): "noise(500ms)",
    }
    for (name, ms), label in labels.items():
        assert make_method(name, fleet, duration_ms=ms).describe() == label
    assert make_method("noise", fleet, duration_ms=500, spread_deg=30).describe() == "noise(500ms,30deg)"
