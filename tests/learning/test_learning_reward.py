"""The Effectiveness Index, EI = I_a / (I_a + I_p) (paper eq. 1), on hand-computed cases."""

from __future__ import annotations

import pytest

from ei_framework.api import REWARDS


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
