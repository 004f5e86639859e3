"""Warm-up: simulated but not measured, as the reference's statistics reset after its warm-up.

The independent expectation: a run of W + D seconds whose window is its last D seconds opens the window at W,
a hard stop that cuts a step exactly as the end of a W-second warm-up does, so a run with warmup=W and
duration=D follows the same trajectories. Everything the warm-up run reports over its whole measured period
must then equal what the long run reports over its window, and the timelines must be the long run's bins
from W on.
"""

from __future__ import annotations

import pytest
from hydra import compose, initialize_config_dir
from omegaconf import OmegaConf

from ei_framework.api import ConfigError
from ei_framework.cli.conf_dir import conf_dir
from ei_framework.cli.run_config import specs_from_config
from ei_framework.sim.simulation import Simulation

WARMUP_S = 120.0  # a multiple of the 60-s timeline bins, so both runs' bins share their edges
MEASURED_S = 180.0


def spec_of(*overrides: str):
    with initialize_config_dir(config_dir=str(conf_dir()), version_base=None):
        cfg = compose("config", overrides=["seed=5", *overrides])
    return specs_from_config(OmegaConf.to_container(cfg, resolve=True))[0]


def both_runs(*overrides: str) -> tuple[dict, dict]:
    """(W + D seconds with the last D as window, warm-up W then D seconds all measured)."""
    total, measured, warmup = WARMUP_S + MEASURED_S, MEASURED_S, WARMUP_S
    long_run = Simulation(spec_of(*overrides, f"duration={total}", f"window={measured}")).run()
    warm = Simulation(
        spec_of(*overrides, f"duration={measured}", f"window={measured}", f"warmup={warmup}")
    ).run()
    return long_run, warm


@pytest.mark.parametrize(
    "overrides", [["robots=30"], ["robots=40", "dt=0.02"]], ids=["reference-dt", "fixed-dt"]
)
def test_a_warmed_up_run_measures_what_a_longer_run_measures_over_the_same_period(overrides):
    long_run, warm = both_runs(*overrides)
    assert long_run["letters_placed"] > warm["letters_placed"] > 0  # the warm-up placed letters too
    assert warm["letters_placed"] == long_run["letters_placed_window"]
    assert warm["words_completed"] == long_run["words_completed_window"]
    assert warm["collisions"] == long_run["collisions_window"]
    assert warm["distance"] == pytest.approx(long_run["distance_window"], rel=1e-12)
    for key in ("letters_placed_window", "collisions_window", "conflicts_window", "words_completed_window"):
        assert warm[key] == long_run[key], key
    assert warm["time_shares_window"] == long_run["time_shares_window"]
    assert warm["sim_seconds"] == pytest.approx(MEASURED_S)
    assert warm["warmup_seconds"] == pytest.approx(WARMUP_S)
    assert long_run["warmup_seconds"] == 0.0
    # The timelines cover the measured period only, from its start.
    skipped = round(WARMUP_S / long_run["letters_timeline_bin_s"])
    assert warm["letters_timeline"] == long_run["letters_timeline"][skipped:]
    assert sum(warm["letters_timeline"]) == warm["letters_placed"]
    warm_bins = warm["learning"]["timeline"]
    long_bins = long_run["learning"]["timeline"][skipped:]
    # From the second bin on the bins are the same. The first differs only by the episodes stamped exactly at
    # W (with a fixed dt many steps end there): the reset, like the window opening, leaves them to the step
    # that ended at W, while the long run's bin [W, W + 60) holds its left edge.
    assert [b["actions"] for b in warm_bins[1:]] == [b["actions"] for b in long_bins[1:]]
    for label, first in warm_bins[0]["actions"].items():
        at_edge = long_bins[0]["actions"][label]["chosen"] - first["chosen"]
        assert 0 <= at_edge <= 0.01 * first["chosen"], label
    assert warm_bins[0]["t0_s"] == 0.0
    assert warm["learning"]["per_action_window"] == long_run["learning"]["per_action_window"]


@pytest.mark.parametrize("path", ["use_kernel_learner=true", "use_kernel_learner=false"])
def test_learning_runs_through_the_warm_up_and_only_measured_episodes_are_reported(path):
    long_run, warm = both_runs("robots=30", "learner=stateless_q", "actions=paper_base", path)
    for key in ("per_action_window", "mean_cost_window", "final_greedy"):
        assert warm["learning"][key] == long_run["learning"][key], key
    assert warm["letters_placed"] == long_run["letters_placed_window"]
    assert warm["python_decisions"] <= long_run["python_decisions"]


@pytest.mark.parametrize(
    ("override", "expected"),
    [
        ("warmup=-1", "warmup=-1.0 is invalid"),
        ("warmup=inf", "warmup=inf is invalid"),
        ("warmup=soon", "warmup"),
    ],
)
def test_a_bad_warmup_is_refused_by_key_before_anything_runs(override, expected):
    with pytest.raises(ConfigError, match=expected):
        spec_of(override)
