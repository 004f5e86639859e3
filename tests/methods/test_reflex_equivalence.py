"""A method's kernel reflex does exactly what its respond() does: same seed, same scene, same trajectories.

The reflex is only a speed-up: learners call respond(), fixed-method runs let the kernel apply the reflex.
Any difference -- a heading off in the last bit, a different draw -- would make the two diverge.
"""

import numpy as np
import pytest

from ei_framework import _kernel as k
from ei_framework.api import METHODS, Conflict
from tests.methods.methodkit import BUILTIN, R, make_method

REFLEX_METHODS = [
    "original", "best_evade", "repel", "noise", "aggression",
    "north", "east", "south", "west", "left", "right", "forward", "back",
]  # fmt: skip
PYTHON_ONLY = ["dynamic_window"]
SIDE = 80.0  # a small map, so that 16 robots meet often
SECONDS = 20.0


def busy_fleet() -> k.Fleet:
    params = k.FleetParams()
    params.width = params.height = SIDE
    params.seed = 99
    grid = np.array([(10.0 + 20 * i, 10.0 + 20 * j) for i in range(4) for j in range(4)])
    buckets = np.vstack([grid[:3], [(20.0, 40.0), (60.0, 40.0), (40.0, 70.0)]])
    fleet = k.Fleet(params, k.Discs(grid, np.full(16, R)), k.Discs(buckets, np.full(len(buckets), R)))
    for robot in range(3):  # three carriers, so that buckets count in their conflicts and gap seeking
        assert fleet.pickup(robot, robot, 1.0)
    return fleet


def run(name: str, params: dict, use_reflex: bool):
    fleet = busy_fleet()
    method = make_method(name, fleet, **params)
    goals = np.random.default_rng(5)
    for robot in range(16):
        fleet.move_to(robot, *goals.uniform(R + 2, SIDE - R - 2, 2))
    for trigger in (k.CONFLICT, k.BLOCKED):
        reflex = method.reflex(trigger) if use_reflex else None
        if reflex is None:
            assert not use_reflex
            fleet.set_reflex(-1, trigger, k.Reflex(k.REFLEX_ASK))
        else:
            fleet.set_reflex(-1, trigger, reflex)
    asked = 0
    while (event := fleet.advance(SECONDS)) is not None:
        time, robot, kind, other_kind, other = event
        if kind == k.ARRIVED:
            fleet.move_to(robot, *goals.uniform(R + 2, SIDE - R - 2, 2))
        else:
            assert kind in (k.CONFLICT, k.BLOCKED)
            asked += 1
            method.respond(Conflict(time, robot, kind, other_kind, other))
    state = {
        "positions": fleet.positions.copy(),
        "headings": fleet.headings.copy(),
        "velocities": fleet.velocities.copy(),
        "collisions": fleet.collisions.copy(),
        "distance": fleet.distance_travelled.copy(),
    }
    return state, fleet.drain_log(), asked


@pytest.mark.parametrize("params", [{"duration_ms": 20}, {"duration_ms": 500}], ids=["20ms", "500ms"])
@pytest.mark.parametrize("name", REFLEX_METHODS)
def test_reflex_and_respond_give_identical_runs(name, params):
    if name == "original":
        params = {"commit_s": 0.25}
    reflex_state, reflex_log, asked_reflex = run(name, params, use_reflex=True)
    python_state, python_log, asked_python = run(name, params, use_reflex=False)
    decisions = np.isin(reflex_log["kind"], (k.CONFLICT, k.BLOCKED)).sum()
    assert asked_reflex == 0
    assert decisions >= 20, "the scene must exercise the method"
    assert asked_python == decisions
    for key, value in reflex_state.items():
        np.testing.assert_array_equal(python_state[key], value, err_msg=key)
    assert python_log.tolist() == reflex_log.tolist()


def test_reflex_capable_set_is_as_documented():
    fleet = busy_fleet()
    for name in BUILTIN:
        method = make_method(name, fleet)
        has = [method.reflex(t) is not None for t in (k.CONFLICT, k.BLOCKED)]
        assert has == ([True, True] if name in REFLEX_METHODS else [False, False]), name
    assert sorted(REFLEX_METHODS + PYTHON_ONLY) == sorted(BUILTIN)
    assert set(BUILTIN) <= set(METHODS.names())


def test_apply_reflex_refuses_a_non_manoeuvre():
    fleet = busy_fleet()
    with pytest.raises(ValueError, match="REFLEX_ASK"):
        fleet.apply_reflex(0, k.Reflex(k.REFLEX_ASK))
    with pytest.raises(ValueError, match="other_kind"):
        fleet.apply_reflex(0, k.Reflex(k.REFLEX_AGGRESSION, 0.2, 50.0), other_kind=7, other=1)
