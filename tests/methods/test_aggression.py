"""Aggression between two robots: who proceeds, who backs away, the tie rule and which draws are compared."""

import math

import pytest

from ei_framework import _kernel as k
from tests.methods.methodkit import CENTRE, DT, angle_between, conflict, fleet_of, make_method


def head_on():
    """Robots 0 and 1 facing each other 10 units apart, both heading for the other's side."""
    x, y = CENTRE
    fleet = fleet_of([(x, y), (x + 10, y)], heading=0.0)
    fleet.set_heading(1, math.pi)
    fleet.move_to(0, x + 60, y)
    fleet.move_to(1, x - 60, y)
    return fleet, make_method("aggression", fleet, duration_ms=300)


def meets(method, robot: int) -> None:
    method.respond(conflict(robot, other_kind=k.ROBOT, other=1 - robot))


def backs_away(fleet, robot: int, heading_before: float) -> bool:
    return fleet.manoeuvre_kinds[robot] == k.MANOEUVRE_DRIVE and (
        angle_between(float(fleet.headings[robot]), heading_before + math.pi) < 1e-12
    )


# The kernel draws the values (uniform in [0, 1)); a scene stages the other robot's latest draw with
# set_aggression, at 0 (nothing is lower) or 1 (every draw is lower), so the expected winner is known.
# The draw order and the tie rule are pinned in cpp/tests/test_fleet.cpp (FleetAggression).


def test_higher_value_proceeds_and_the_other_backs_away():
    fleet, method = head_on()
    fleet.set_aggression(1, 0.0)
    meets(method, 0)  # robot 0's fresh draw is >= 0 (a tie goes to robot 0, the lower index): it proceeds
    assert fleet.manoeuvre_kinds[0] == k.MANOEUVRE_PROCEED
    assert 0.0 <= fleet.aggression[0] < 1.0 and fleet.aggression[1] == 0.0  # robot 1 was not redrawn
    fleet.set_aggression(0, 1.0)
    meets(method, 1)  # robot 1 draws afresh, below robot 0's latest 1.0: it backs away
    assert backs_away(fleet, 1, math.pi)
    assert fleet.aggression[1] < 1.0


def test_lower_value_backs_away():
    fleet, method = head_on()
    fleet.set_aggression(1, 1.0)
    meets(method, 0)
    assert backs_away(fleet, 0, 0.0)


def test_the_other_robots_value_is_its_most_recent_draw():
    fleet, method = head_on()
    meets(method, 0)  # robot 1 never drew: it gets a value now, and the decision follows the two values
    a0, a1 = float(fleet.aggression[0]), float(fleet.aggression[1])
    assert not math.isnan(a1)
    assert (fleet.manoeuvre_kinds[0] == k.MANOEUVRE_PROCEED) == (a0 >= a1)
    meets(method, 1)  # robot 1 draws afresh; robot 0's value is unchanged and is the one compared
    assert fleet.aggression[0] == a0 and fleet.aggression[1] != a1
    proceeds = fleet.manoeuvre_kinds[1] == k.MANOEUVRE_PROCEED
    assert proceeds == (float(fleet.aggression[1]) > a0)


def test_the_kernel_reflex_and_respond_are_the_same_rule():
    method = head_on()[1]
    reflex = method.reflex(k.CONFLICT)
    assert reflex is not None and reflex.kind == k.REFLEX_AGGRESSION
    assert reflex.duration_s == pytest.approx(0.3)


@pytest.mark.parametrize(
    ("trigger", "other_kind", "other"),
    [(k.CONFLICT, k.BUCKET, 0), (k.CONFLICT, k.WALL, k.NORTH), (k.BLOCKED, k.NONE, -1)],
    ids=["bucket", "wall", "blocked"],
)
def test_backs_away_from_anything_but_a_robot_without_drawing(trigger, other_kind, other):
    fleet, method = head_on()
    method.respond(conflict(0, trigger, other_kind, other))
    assert backs_away(fleet, 0, 0.0)
    assert math.isnan(fleet.aggression[0]) and math.isnan(fleet.aggression[1])  # nothing was drawn


def test_proceed_keeps_the_task_going_for_the_duration_with_the_conflict_test_off():
    fleet, method = head_on()
    fleet.set_aggression(1, 0.0)
    meets(method, 0)
    fleet.set_reflex(1, k.CONFLICT, k.Reflex(k.REFLEX_HOLD, 10.0))  # robot 1 stands aside, still in the way
    fleet.set_reflex(1, k.BLOCKED, k.Reflex(k.REFLEX_HOLD, 10.0))
    event = fleet.advance(0.3 - DT / 2)
    # Robot 0 drives on into robot 1 (no conflict raised) until the proceed ends at 0.3 s.
    assert event is None or event[1] != 0
    assert fleet.positions[0, 0] > CENTRE[0]
    log = fleet.drain_log()
    assert not ((log["robot"] == 0) & (log["kind"] == k.CONFLICT)).any()


def test_getting_stuck_while_proceeding_ends_the_proceed_before_the_new_decision():
    x, y = CENTRE
    # Robot 1 stands in robot 0's way, 0.5 units apart; no collision penalty, so robot 0 keeps retrying.
    fleet = fleet_of([(x, y), (x + 8.5, y)], heading=0.0, collision_penalty=0.0)
    fleet.move_to(0, x + 60, y)
    method = make_method("aggression", fleet, duration_ms=2000)
    fleet.set_aggression(1, 0.0)
    meets(method, 0)
    event = fleet.advance(2.0)
    # Robot 0 bumps into robot 1 and stands: the stuck rule fires long before the 2-s proceed ends.
    assert event is not None and event[1:3] == (0, k.BLOCKED) and event[0] < 0.5
    log = fleet.drain_log()
    mine = log[log["robot"] == 0]
    assert mine["kind"][-2:].tolist() == [k.MANOEUVRE_DONE, k.BLOCKED]
    assert mine["time"][-2] == mine["time"][-1] == event[0]
    assert fleet.manoeuvre_kinds[0] == k.MANOEUVRE_NONE
