"""Multi-state Q (paper section 4.3) on the EI cost: Q(s,a) <- Q + rho (R + gamma min Q(s') - Q)."""

from __future__ import annotations

from collections import Counter

import pytest

from tests.learning.learnkit import actions, assert_frequencies, learner

TWO = actions("north(500ms)", "east(500ms)")


def test_backup_sequence_by_hand():
    m = learner("multistate_q", TWO, robots=2, states=3, rho=0.5, epsilon=0.1, gamma=0.7)
    # (s, a, cost, s', Q(s, a) afterwards), each worked out by hand; unvisited rows are all 0.
    steps = [
        (0, 1, 0.4, 2, 0.2),  # target 0.4 + 0.7 * 0 -> 0 + 0.5 * 0.4
        (2, 0, 0.6, 0, 0.3),  # min Q(0) = min(0, 0.2) = 0 -> 0.5 * 0.6
        (2, 1, 0.8, 1, 0.4),  # row 1 unvisited -> 0.5 * 0.8
        (0, 0, 0.2, 0, 0.1),  # s == s': min Q(0) = min(0, 0.2) = 0 before the update -> 0.5 * 0.2
        (0, 0, 0.2, 0, 0.185),  # min Q(0) = min(0.1, 0.2) = 0.1: target 0.27 -> 0.1 + 0.5 * 0.17
        (0, 1, 0.5, 2, 0.455),  # min Q(2) = min(0.3, 0.4) = 0.3: target 0.71 -> 0.2 + 0.5 * 0.51
        (1, 1, 0.0, 0, 0.06475),  # min Q(0) = min(0.185, 0.455): target 0.1295 -> 0.5 * 0.1295
    ]
    for s, a, cost, s_next, expected in steps:
        m.update(0, a, cost, s, s_next)
        assert m.q[0][s][a] == pytest.approx(expected, abs=1e-12), (s, a)
    assert m.q[0][0] == pytest.approx([0.185, 0.455])
    assert m.q[0][1] == pytest.approx([0.0, 0.06475])
    assert m.q[0][2] == pytest.approx([0.3, 0.4])
    assert not m.q[1], "one robot's cost must not reach another robot's table"


def test_gamma_zero_is_stateless_per_state():
    m = learner("multistate_q", TWO, states=2, rho=0.5, epsilon=0.0, gamma=0.0)
    m.update(0, 0, 0.8, 1, 1)
    m.update(0, 1, 0.4, 1, 1)
    m.update(0, 1, 0.2, 1, 1)
    assert m.q[0][1] == pytest.approx([0.4, 0.2])  # east: 0.2, then 0.2 + 0.5 (0.2 - 0.2)


def test_greedy_is_per_state():
    m = learner("multistate_q", TWO, states=2, rho=1.0, epsilon=0.0, gamma=0.0)
    m.update(0, 0, 0.9, 0, 0)  # state 0: east is best
    m.update(0, 1, 0.9, 1, 1)  # state 1: north is best
    assert {m.choose(0, 0) for _ in range(100)} == {1}
    assert {m.choose(0, 1) for _ in range(100)} == {0}
    assert m.greedy_action(0, 0) == 1 and m.greedy_action(0, 1) == 0


def test_epsilon_greedy_in_a_state():
    m = learner("multistate_q", actions("a", "b", "c", "d"), states=5, rho=1.0, epsilon=0.1, seed=2)
    for a in (0, 1, 3):
        m.update(0, a, 0.9, 4, 0)
    n = 20_000
    counts = Counter(m.choose(0, 4) for _ in range(n))
    assert_frequencies(counts, {0: 0.025, 1: 0.025, 2: 0.925, 3: 0.025}, n)


def test_multistate_declares_that_it_uses_state():
    assert learner("multistate_q", TWO).uses_state
    assert not learner("stateless_q", TWO).uses_state
    assert not learner("hierarchical_q", TWO).uses_state
