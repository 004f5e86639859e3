"""What the Learner base gives every learner: its seed, its generator, and the action set's grouping."""

from __future__ import annotations

import random

import numpy as np
import pytest

from ei_framework import _kernel
from ei_framework.api import LEARNERS, ActionSet, ConfigError
from tests.learning.learnkit import learner

PAIR = ActionSet.of([("repel", "repel(200ms)"), ("noise", "noise(500ms)")])


def test_action_sets_group_by_class_in_first_appearance_order():
    labels = ["noise(200ms)", "original", "noise(500ms)", "repel(20ms)", "original(fast)"]
    s = ActionSet.of((label.split("(")[0], label) for label in labels)
    assert s.labels == tuple(labels)
    assert s.classes == ("noise", "original", "repel")
    assert s.class_of == (0, 1, 0, 2, 1)
    assert [s.members(c) for c in range(3)] == [[0, 2], [1, 4], [3]]
    assert s.size == 5


def test_a_repeated_label_is_refused_by_name():
    with pytest.raises(ConfigError, match=r"actions: the action set lists a\(1\), b more than once"):
        ActionSet.of([("a", "a(1)"), ("b", "b"), ("a", "a(1)"), ("b", "b")])


@pytest.mark.parametrize(
    ("name", "source"),
    [
        ("stateless_q", _kernel.Random),  # kernel_program: both paths draw the kernel's numbers
        ("multistate_q", _kernel.Random),
        ("random", _kernel.Random),
        ("hierarchical_q", random.Random),  # no kernel backend: the standard library's generator
        ("fixed", random.Random),
    ],
)
def test_each_learner_draws_from_its_declared_generator_seeded_with_its_seed(name, source):
    made = learner(name, PAIR, seed=3)
    assert LEARNERS.get(name).random_source is source
    assert type(made.random) is source
    # The seed is the first draw of the learner's rng, and the generator is made from it once.
    assert made.seed == int(np.random.default_rng(3).integers(2**63))
    fresh = source(made.seed)
    assert [made.random.random() for _ in range(3)] == [fresh.random() for _ in range(3)]
