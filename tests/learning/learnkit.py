"""Shared builders for the learning tests: action sets, learners, stub fleets and composed configs."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from hydra import compose, initialize_config_dir
from omegaconf import OmegaConf

from ei_framework import _kernel
from ei_framework.api import LEARNERS, ActionSet, build_params
from ei_framework.cli.conf_dir import conf_dir


def actions(*labels: str) -> ActionSet:
    """The action set the core builds for methods labelled so, e.g. ``repel(200ms)`` of class ``repel``."""
    return ActionSet.of((label.split("(")[0], label) for label in labels)


def learner(
    name: str, action_set: ActionSet, *, robots: int = 1, states: int = 1, seed: int = 0, **params: Any
):
    """The registered learner ``name`` with ``params`` checked as a config would be."""
    cls = LEARNERS.get(name)
    return cls(build_params(cls, "learner", params), action_set, robots, states, np.random.default_rng(seed))


def sigma_bound(n: int, p: float, sigmas: float = 4.0) -> float:
    """``sigmas`` binomial standard deviations of a count of n draws with probability p."""
    return sigmas * math.sqrt(n * p * (1.0 - p))


def assert_frequencies(counts: dict[int, int], expected: dict[int, float], n: int) -> None:
    """Every count within 4 sigma of its binomial expectation; values missing from ``counts`` count 0."""
    assert sum(counts.values()) == n
    assert set(counts) <= set(expected), f"unexpected values {set(counts) - set(expected)}"
    for value, p in expected.items():
        got = counts.get(value, 0)
        assert abs(got - n * p) <= sigma_bound(n, p), f"value {value}: {got} of {n}, expected {n * p:.1f}"


class FakeFleet:
    """The part of ``_kernel.Fleet`` the Coordinator touches, with interval times set by the test."""

    def __init__(self, robots: int) -> None:
        self.robot_count = robots
        self.last_resume_time = np.full(robots, -np.inf)
        self.manoeuvre_kinds = np.full(robots, _kernel.MANOEUVRE_NONE, dtype=np.int8)
        self.reflexes: list[tuple[int, int, _kernel.Reflex]] = []
        self.proceeds: list[tuple[int, float]] = []

    def set_reflex(self, robot: int, trigger: int, reflex: _kernel.Reflex) -> None:
        self.reflexes.append((robot, trigger, reflex))

    def begin_proceed(self, robot: int, duration: float) -> None:
        self.proceeds.append((robot, duration))
        self.manoeuvre_kinds[robot] = _kernel.MANOEUVRE_PROCEED


def composed_config(*overrides: str) -> dict[str, Any]:
    """The resolved ``ei-run`` config for ``overrides``, as ``ei-run`` hands it to ``specs_from_config``."""
    with initialize_config_dir(version_base="1.3", config_dir=str(conf_dir()), job_name="learning_tests"):
        cfg = compose(config_name="config", overrides=list(overrides))
    plain = OmegaConf.to_container(cfg, resolve=True)
    assert isinstance(plain, dict)
    plain.pop("hydra", None)
    return {str(k): v for k, v in plain.items()}
