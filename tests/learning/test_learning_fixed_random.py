"""The non-learning baselines: ``fixed`` (one configured action) and ``random`` (uniform)."""

from __future__ import annotations

from collections import Counter

import pytest

from ei_framework.api import ConfigError
from tests.learning.learnkit import actions, assert_frequencies, learner

THREE = actions("repel(200ms)", "noise(500ms)", "best_evade(200ms)")


@pytest.mark.parametrize("index", [0, 1, 2])
def test_fixed_always_chooses_the_configured_index(index):
    f = learner("fixed", THREE, robots=4, action=index)
    assert {f.choose(r, s) for r in range(4) for s in range(3) for _ in range(20)} == {index}
    assert f.constant_action == index
    f.update(0, index, 0.7, 0, 0)
    assert f.choose(0, 0) == index and f.greedy_action(3, 0) == index


def test_fixed_index_beyond_the_action_set_names_the_key_and_the_size():
    with pytest.raises(ConfigError, match=r"learner\.action=3 .*the action set has 3 action") as raised:
        learner("fixed", THREE, action=3)
    message = str(raised.value)
    assert "repel(200ms), noise(500ms), best_evade(200ms)" in message
    assert "< 3" in message


def test_fixed_negative_index_is_a_config_error():
    with pytest.raises(ConfigError, match=r"learner\.action=-1"):
        learner("fixed", THREE, action=-1)


def test_random_is_uniform_and_never_constant():
    r = learner("random", THREE, robots=2, seed=8)
    assert r.constant_action is None
    n = 9000
    counts = Counter(r.choose(k % 2, 0) for k in range(n))
    assert_frequencies(counts, dict.fromkeys(range(3), 1 / 3), n)


def test_random_ignores_costs():
    r = learner("random", THREE, seed=8)
    for _ in range(50):
        r.update(0, 0, 1.0, 0, 0)
        r.update(0, 1, 0.0, 0, 0)
    n = 6000
    assert_frequencies(Counter(r.choose(0, 0) for _ in range(n)), dict.fromkeys(range(3), 1 / 3), n)
