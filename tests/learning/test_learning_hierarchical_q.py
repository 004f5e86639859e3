"""Hierarchical Q (paper section 4.2.2): a class table and per-class member tables, one EI for both."""

from __future__ import annotations

from collections import Counter

import pytest

from tests.learning.learnkit import actions, assert_frequencies, learner

# Classes in first-appearance order: repel = 0 (actions 0, 1), noise = 1 (actions 2, 4), best_evade = 2 (3).
SET = actions("repel(200ms)", "repel(500ms)", "noise(200ms)", "best_evade(200ms)", "noise(500ms)")


def test_action_set_grouping():
    assert SET.classes == ("repel", "noise", "best_evade")
    assert SET.members(1) == [2, 4]


def test_class_and_member_tables_take_the_same_cost():
    h = learner("hierarchical_q", SET, robots=2, rho=0.5, epsilon=0.1)
    h.update(0, 4, 0.6, 0, 0)  # noise(500ms): class noise 0.3, its member 0.3
    assert h.class_q[0] == pytest.approx([0.0, 0.3, 0.0])
    assert h.member_q[0][1] == pytest.approx([0.0, 0.3])
    h.update(0, 2, 0.2, 0, 0)  # noise(200ms): class 0.3 + 0.5 (0.2 - 0.3) = 0.25, member 0 + 0.5 * 0.2
    assert h.class_q[0] == pytest.approx([0.0, 0.25, 0.0])
    assert h.member_q[0][1] == pytest.approx([0.1, 0.3])
    h.update(0, 0, 1.0, 0, 0)  # repel(200ms)
    h.update(0, 3, 0.8, 0, 0)  # best_evade(200ms), the only member of its class
    assert h.class_q[0] == pytest.approx([0.5, 0.25, 0.4])
    assert h.member_q[0] == [pytest.approx([0.5, 0.0]), pytest.approx([0.1, 0.3]), pytest.approx([0.4])]
    assert h.class_q[1] == [0.0, 0.0, 0.0]
    assert h.member_q[1] == [[0.0, 0.0], [0.0, 0.0], [0.0]]


def test_greedy_member_and_greedy_action():
    h = learner("hierarchical_q", SET, rho=0.5, epsilon=0.1)
    for action, cost in ((4, 0.6), (2, 0.2), (0, 1.0), (3, 0.8)):
        h.update(0, action, cost, 0, 0)
    # Member tables: repel [0.5, 0.0], noise [0.1, 0.3], best_evade [0.4]; classes [0.5, 0.25, 0.4].
    assert h.greedy_member(0, 0) == 1  # repel(500ms), untried, still at 0
    assert h.greedy_member(0, 1) == 2  # noise(200ms)
    assert h.greedy_member(0, 2) == 3
    assert h.greedy_action(0, 0) == 2  # class noise, then its member noise(200ms)


def _trained(epsilon: float, seed: int = 0):
    h = learner("hierarchical_q", SET, rho=1.0, epsilon=epsilon, seed=seed)
    h.update(0, 0, 0.5, 0, 0)  # class repel 0.5; member repel(200ms) 0.5, repel(500ms) untried at 0
    h.update(0, 4, 0.1, 0, 0)  # class noise 0.1; member noise(500ms) 0.1, noise(200ms) untried at 0
    h.update(0, 3, 0.3, 0, 0)  # class best_evade 0.3
    return h


def test_choice_is_class_then_member():
    h = _trained(epsilon=0.0)
    # repel(500ms) and noise(200ms) both have member Q 0, but only noise is the best class.
    assert {h.choose(0, 0) for _ in range(300)} == {2}


def test_exploring_choice_frequencies_follow_class_then_member():
    h = _trained(epsilon=0.1, seed=9)
    explore_class, explore_member = 0.1 / 3, 0.1 / 2
    best_class = 0.9 + explore_class
    expected = {
        0: explore_class * explore_member,  # repel class explored, then its worse member
        1: explore_class * (0.9 + explore_member),  # repel class explored, its better member
        2: best_class * (0.9 + explore_member),
        3: explore_class,  # best_evade's single member
        4: best_class * explore_member,
    }
    assert sum(expected.values()) == pytest.approx(1.0)
    n = 20_000
    assert_frequencies(Counter(h.choose(0, 0) for _ in range(n)), expected, n)
