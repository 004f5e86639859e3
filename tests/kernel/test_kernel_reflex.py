"""The bound Reflex and LearnerParams: checked once when made, immutable, comparable, what the fleet takes."""

import math
import pickle

import numpy as np
import pytest

from ei_framework import _kernel as k
from ei_framework import api

KINDS = [
    "REFLEX_ASK", "REFLEX_EVADE", "REFLEX_DRIVE_RELATIVE", "REFLEX_DRIVE_ABSOLUTE", "REFLEX_DRIVE_BEST_EVADE",
    "REFLEX_HOLD", "REFLEX_PROCEED", "REFLEX_AGGRESSION",
]  # fmt: skip


def one_robot_fleet() -> k.Fleet:
    robot = k.Discs(np.array([[100.0, 150.0]]), np.array([4.0]))
    return k.Fleet(k.FleetParams(), robot, k.Discs(np.zeros((0, 2)), np.zeros(0)))


def test_fields_are_named_with_units_and_default_to_zero():
    r = k.Reflex(k.REFLEX_DRIVE_RELATIVE, duration_s=0.2, speed=50.0, angle_rad=math.pi, spread_rad=0.5)
    assert (r.kind, r.duration_s, r.speed, r.angle_rad, r.spread_rad) == (2, 0.2, 50.0, math.pi, 0.5)
    ask = k.Reflex(k.REFLEX_ASK)
    assert (ask.kind, ask.duration_s, ask.speed, ask.angle_rad, ask.spread_rad) == (0, 0.0, 0.0, 0.0, 0.0)


def test_the_public_api_exports_the_kernel_type_itself():
    assert api.Reflex is k.Reflex


@pytest.mark.parametrize("kind", [-1, 8, 99])
def test_an_unknown_kind_is_refused_with_the_allowed_names(kind):
    with pytest.raises(ValueError, match=f"got {kind}") as error:
        k.Reflex(kind)
    for name in KINDS:
        assert name in str(error.value)


@pytest.mark.parametrize(
    ("values", "field"),
    [
        ({"duration_s": -0.1}, "duration"),
        ({"duration_s": math.inf}, "duration"),
        ({"speed": -1.0}, "speed"),
        ({"speed": math.nan}, "speed"),
        ({"angle_rad": math.inf}, "angle"),
        ({"spread_rad": -0.5}, "spread"),
    ],
)
def test_values_are_checked_when_the_reflex_is_made(values, field):
    with pytest.raises(ValueError, match=f"reflex {field}"):
        k.Reflex(k.REFLEX_HOLD, **values)


def test_a_reflex_is_immutable():
    r = k.Reflex(k.REFLEX_HOLD, 1.0)
    with pytest.raises(AttributeError):
        r.duration_s = -5.0  # type: ignore[misc]
    with pytest.raises(AttributeError):
        r.kind = 99  # type: ignore[misc]


def test_equality_hash_repr_and_pickle_follow_the_fields():
    a = k.Reflex(k.REFLEX_DRIVE_ABSOLUTE, 0.5, 50.0, math.pi / 2)
    assert a == k.Reflex(3, duration_s=0.5, speed=50.0, angle_rad=math.pi / 2)
    assert a != k.Reflex(3, duration_s=0.5, speed=50.0, angle_rad=0.0)
    assert a != (3, 0.5, 50.0, math.pi / 2, 0.0)  # a tuple is no reflex
    assert len({a, k.Reflex(3, 0.5, 50.0, math.pi / 2), k.Reflex(k.REFLEX_ASK)}) == 2
    fields = f"duration_s=0.5, speed=50.0, angle_rad={math.pi / 2!r}, spread_rad=0.0"
    assert repr(a) == f"Reflex(REFLEX_DRIVE_ABSOLUTE, {fields})"
    assert pickle.loads(pickle.dumps(a)) == a


def test_the_fleet_takes_reflex_objects_only():
    fleet = one_robot_fleet()
    fleet.set_reflex(-1, k.CONFLICT, k.Reflex(k.REFLEX_HOLD, 0.5))
    with pytest.raises(TypeError):
        fleet.set_reflex(-1, k.CONFLICT, k.REFLEX_HOLD, 0.5)  # the old positional form
    with pytest.raises(TypeError):
        fleet.apply_reflex(0, k.REFLEX_HOLD, 0.5)
    fleet.apply_reflex(0, k.Reflex(k.REFLEX_HOLD, 0.5))
    assert fleet.manoeuvre_kinds[0] == k.MANOEUVRE_HOLD
    with pytest.raises(ValueError, match="REFLEX_ASK"):
        fleet.apply_reflex(0, k.Reflex(k.REFLEX_ASK))


def test_drive_relative_applied_now_wraps_heading_plus_angle():
    fleet = one_robot_fleet()
    fleet.set_heading(0, 2.5)
    fleet.apply_reflex(0, k.Reflex(k.REFLEX_DRIVE_RELATIVE, 1.0, 50.0, math.pi))
    fleet.advance(0.05)
    vx, vy = fleet.velocities[0]
    # 2.5 + pi = 5.64 rad, wrapped: 5.64 - 2 pi = -0.64 rad; the robot accelerates along it.
    assert math.atan2(vy, vx) == pytest.approx(2.5 + math.pi - 2 * math.pi)
    assert fleet.headings[0] == k.wrap_angle(2.5 + math.pi)
    assert api.wrap_angle is k.wrap_angle


@pytest.mark.parametrize(
    ("angle", "wrapped"),
    [(0.0, 0.0), (math.pi, math.pi), (-math.pi, math.pi), (3 * math.pi, math.pi), (7.0, 7.0 - 2 * math.pi)],
)
def test_wrap_angle_lands_in_minus_pi_exclusive_to_pi(angle, wrapped):
    assert k.wrap_angle(angle) == pytest.approx(wrapped, abs=1e-15)


def test_learner_params_is_a_class_with_keyword_defaults():
    p = k.LearnerParams(rho=0.3, multistate=True)
    assert (p.rho, p.epsilon, p.gamma, p.multistate) == (0.3, 0.1, 0.0, True)
    assert repr(p) == "LearnerParams(rho=0.3, epsilon=0.1, gamma=0.0, multistate=True)"


def test_install_learner_takes_params_features_reflex_pairs_and_a_seed():
    fleet = one_robot_fleet()
    hold = k.Reflex(k.REFLEX_HOLD, 0.5)
    with pytest.raises(ValueError, match="rho"):
        fleet.install_learner(k.LearnerParams(rho=2.0), [], [(hold, hold)], 0)
    with pytest.raises(ValueError, match="both triggers"):
        fleet.install_learner(k.LearnerParams(), [], [(hold, k.Reflex(k.REFLEX_ASK))], 0)
    with pytest.raises(TypeError):
        fleet.install_learner(k.LearnerParams(), [], [(hold, hold, hold)], 0)
    fleet.install_learner(k.LearnerParams(), [k.StateFeature.heading(4)], [(hold, hold), (hold, hold)], 7)
    assert fleet.has_learner
    assert list(fleet.learner_q(0, 3)) == [0.0, 0.0]
