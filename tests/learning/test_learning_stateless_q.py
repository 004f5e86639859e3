"""Stateless Q-learning on the EI cost (paper section 3): Q(a) <- Q(a) + rho (EI - Q(a)), min-greedy."""

from __future__ import annotations

from collections import Counter

import pytest

from tests.learning.learnkit import actions, assert_frequencies, learner

FOUR = actions("original", "repel(200ms)", "noise(500ms)", "best_evade(200ms)")


def test_update_sequence_by_hand():
    q = learner("stateless_q", FOUR, robots=2, rho=0.5, epsilon=0.1)
    # (action, cost, Q of that action afterwards), each by hand from Q + 0.5 (cost - Q), Q starting at 0.
    steps = [
        (1, 0.4, 0.2),  # 0 + 0.5 * 0.4
        (1, 0.2, 0.2),  # 0.2 + 0.5 * (0.2 - 0.2)
        (1, 1.0, 0.6),  # 0.2 + 0.5 * 0.8
        (1, 0.0, 0.3),  # 0.6 - 0.5 * 0.6
        (3, 0.5, 0.25),
        (3, 0.25, 0.25),
    ]
    for action, cost, expected in steps:
        q.update(0, action, cost, 0, 0)
        assert q.q[0][action] == pytest.approx(expected, abs=1e-12)
    assert q.q[0] == pytest.approx([0.0, 0.3, 0.0, 0.25], abs=1e-12)
    assert q.q[1] == [0.0, 0.0, 0.0, 0.0], "one robot's cost must not reach another robot's table"


def test_rate_one_forgets_everything_but_the_last_cost():
    q = learner("stateless_q", FOUR, rho=1.0, epsilon=0.0)
    for cost in (0.9, 0.1, 0.7):
        q.update(0, 2, cost, 0, 0)
    assert q.q[0][2] == pytest.approx(0.7)


def test_greedy_picks_the_smallest_cost():
    q = learner("stateless_q", FOUR, rho=1.0, epsilon=0.0)
    for action, cost in enumerate((0.3, 0.1, 0.5, 0.2)):
        q.update(0, action, cost, 0, 0)
    assert {q.choose(0, 0) for _ in range(200)} == {1}
    assert q.greedy_action(0, 0) == 1


def test_ties_are_broken_uniformly():
    q = learner("stateless_q", FOUR, rho=1.0, epsilon=0.0, seed=3)
    q.update(0, 0, 0.2, 0, 0)
    for action in (1, 2, 3):
        q.update(0, action, 0.1, 0, 0)
    n = 6000
    counts = Counter(q.choose(0, 0) for _ in range(n))
    assert_frequencies(counts, {1: 1 / 3, 2: 1 / 3, 3: 1 / 3}, n)
    assert q.greedy_action(0, 0) == 1, "telemetry's greedy action breaks ties by the first index"


def test_untried_actions_tie_at_zero_and_are_all_tried():
    q = learner("stateless_q", FOUR, rho=0.5, epsilon=0.0, seed=4)
    n = 4000
    counts = Counter(q.choose(0, 0) for _ in range(n))
    assert_frequencies(counts, dict.fromkeys(range(4), 0.25), n)


def test_epsilon_greedy_frequencies_within_binomial_bounds():
    q = learner("stateless_q", FOUR, rho=1.0, epsilon=0.1, seed=5)
    for action in (0, 2, 3):
        q.update(0, action, 0.9, 0, 0)  # action 1 stays at 0: clearly best
    n = 20_000
    counts = Counter(q.choose(0, 0) for _ in range(n))
    best = 0.9 + 0.1 / 4  # exploit, or explore and hit the best by chance
    assert_frequencies(counts, {0: 0.025, 1: best, 2: 0.025, 3: 0.025}, n)


def test_epsilon_one_is_uniform():
    q = learner("stateless_q", FOUR, rho=1.0, epsilon=1.0, seed=6)
    q.update(0, 0, 0.9, 0, 0)
    n = 8000
    assert_frequencies(Counter(q.choose(0, 0) for _ in range(n)), dict.fromkeys(range(4), 0.25), n)


def test_same_seed_same_choices_other_seed_other_choices():
    def draws(seed):
        q = learner("stateless_q", FOUR, robots=3, rho=0.5, epsilon=0.3, seed=seed)
        out = []
        for k in range(300):
            robot = k % 3
            action = q.choose(robot, 0)
            q.update(robot, action, (k % 7) / 7, 0, 0)
            out.append(action)
        return out

    assert draws(11) == draws(11)
    assert draws(11) != draws(12)


@pytest.mark.parametrize(("key", "value"), [("rho", 1.5), ("epsilon", -0.1)])
def test_rates_outside_unit_interval_are_config_errors(key, value):
    from ei_framework.api import ConfigError

    with pytest.raises(ConfigError, match=rf"learner\.{key}={value}"):
        learner("stateless_q", FOUR, **{key: value})
