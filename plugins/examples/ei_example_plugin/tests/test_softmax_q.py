"""Unit tests of the softmax_q learner: the Boltzmann choice over costs and the stateless update."""

from __future__ import annotations

import math
import random

import numpy as np
import pytest
from ei_framework.api import LEARNERS, ActionSet, ConfigError, build_params

from ei_example_plugin.softmax_q import SoftmaxQ, boltzmann_min

ACTIONS = ActionSet(
    labels=("original", "repel(200ms)", "zigzag(60deg,200ms)"),
    class_of=(0, 1, 2),
    classes=("original", "repel", "zigzag"),
)


def make(n_robots: int = 2, **values: object) -> SoftmaxQ:
    params = build_params(SoftmaxQ, "learner", dict(values))
    return SoftmaxQ(params, ACTIONS, n_robots, 1, np.random.default_rng(0))


def test_registered_through_the_entry_point():
    assert LEARNERS.get("softmax_q") is SoftmaxQ
    assert SoftmaxQ.uses_state is False


def test_choice_frequencies_follow_exp_of_minus_cost_over_temperature():
    q, temperature, draws = [0.2, 0.3, 0.5], 0.1, 40_000
    rng = random.Random(1)
    counts = [0, 0, 0]
    for _ in range(draws):
        counts[boltzmann_min(q, temperature, rng)] += 1
    weights = [math.exp(-v / temperature) for v in q]
    for count, weight in zip(counts, weights, strict=True):
        p = weight / sum(weights)
        # Four binomial standard errors: a seeded draw, so this is a fixed check, not a flaky one.
        assert abs(count / draws - p) < 4 * math.sqrt(p * (1 - p) / draws)


def test_a_cold_choice_is_the_smallest_cost_and_huge_costs_do_not_overflow():
    rng = random.Random(2)
    assert {boltzmann_min([5.0, 1e-9, 3.0], 1e-6, rng) for _ in range(200)} == {1}
    assert boltzmann_min([1e308, 0.0], 1e-300, rng) == 1


def test_update_moves_only_this_robots_q_towards_the_cost():
    learner = make(rho=0.5)
    learner.update(robot=0, action=1, cost=0.8, state=0, next_state=0)
    learner.update(robot=0, action=1, cost=0.8, state=0, next_state=0)
    assert learner.q[0] == [0.0, pytest.approx(0.6), 0.0]
    assert learner.q[1] == [0.0, 0.0, 0.0]


def test_learnt_costs_steer_the_choice_and_the_greedy_action():
    learner = make(n_robots=1, rho=1.0, temperature=0.05)
    for action, cost in enumerate([0.9, 0.1, 0.6]):
        learner.update(0, action, cost, 0, 0)
    choices = [learner.choose(0, 0) for _ in range(2000)]
    assert choices.count(1) / len(choices) > 0.99  # the next best is worse by 10 temperatures
    assert learner.greedy_action(0, 0) == 1


@pytest.mark.parametrize(
    ("values", "message"),
    [
        ({"rho": 1.5}, "learner.rho=1.5 is invalid"),
        ({"temperature": 0}, "learner.temperature=0.0 is invalid"),
        ({"epsilon": 0.1}, "learner.epsilon: unknown parameter"),
    ],
)
def test_bad_parameters_are_refused_with_the_key(values, message):
    with pytest.raises(ConfigError, match=message):
        build_params(SoftmaxQ, "learner", values)
