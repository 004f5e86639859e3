"""The Effectiveness Index, EI = I_a / (I_a + I_p) (paper eq. 1), on hand-computed cases."""

from __future__ import annotations

import numpy as np
import pytest

from ei_framework.api import REWARDS, Reward


@pytest.fixture
def ei():
    cls = REWARDS.get("ei")
    return cls(cls.Params())


@pytest.mark.parametrize(
    ("active_s", "passive_s", "expected"),
    [
        (0.001, 0.001, 0.5),  # paper: 1 ms coordinating, 1 ms on task afterwards
        (5.0, 20.0, 0.2),  # paper: 5 s coordinating, 20 s on task afterwards
        (3.0, 1.0, 0.75),
        (1.0, 3.0, 0.25),
        (2.0, 0.0, 1.0),  # coordinated, then conflicted at once: all cost
        (0.0, 0.0, 1.0),  # an instant answer followed by an instant new conflict bought nothing
        (0.0, 4.0, 0.0),  # an instant answer that bought a stretch on task costs nothing
    ],
)
def test_effectiveness_index_by_hand(ei, active_s, passive_s, expected):
    assert ei.cost(active_s, passive_s) == pytest.approx(expected, rel=1e-12, abs=1e-15)


def test_lower_is_better_for_the_same_coordination_time(ei):
    assert ei.cost(1.0, 10.0) < ei.cost(1.0, 5.0) < ei.cost(1.0, 1.0)


@pytest.mark.parametrize(("active_s", "passive_s"), [(-0.1, 1.0), (1.0, -1e-9), (-1.0, -1.0)])
def test_negative_interval_raises(ei, active_s, passive_s):
    with pytest.raises(ValueError, match="must be >= 0"):
        ei.cost(active_s, passive_s)


def test_array_costs_equal_the_scalar_cost_bit_for_bit(ei):
    rng = np.random.default_rng(3)
    active = np.concatenate([rng.exponential(0.5, 500), [0.0, 0.0, 2.0]])
    passive = np.concatenate([rng.exponential(3.0, 500), [0.0, 4.0, 0.0]])
    active[::7] = 0.0
    expected = [ei.cost(a, p) for a, p in zip(active.tolist(), passive.tolist(), strict=True)]
    assert ei.costs(active, passive).tolist() == expected
    # The base class's default (a loop over cost) gives the same.
    assert Reward.costs(ei, active, passive).tolist() == expected


def test_array_costs_reject_a_negative_interval(ei):
    with pytest.raises(ValueError, match="must be >= 0"):
        ei.costs(np.array([1.0, -0.5]), np.array([1.0, 1.0]))
