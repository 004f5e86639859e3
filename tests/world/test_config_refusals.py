"""Values that used to hang, crash with a traceback or run under a wrong label are refused by their key,
quickly, before anything is built (issue 13 findings 7, 12 and 13; the overrides are the issue's)."""

from __future__ import annotations

import time

import pytest
from hydra import compose, initialize_config_dir
from omegaconf import OmegaConf

from ei_framework.api import ConfigError
from ei_framework.cli.conf_dir import conf_dir
from ei_framework.cli.run_config import MAX_REPLICATIONS, specs_from_config


def specs(*overrides: str):
    with initialize_config_dir(config_dir=str(conf_dir()), version_base=None):
        cfg = compose("config", overrides=list(overrides))
    return specs_from_config(OmegaConf.to_container(cfg, resolve=True))


def refused_quickly(match: str, *overrides: str) -> ConfigError:
    started = time.perf_counter()
    with pytest.raises(ConfigError, match=match) as caught:
        specs(*overrides)
    assert time.perf_counter() - started < 5, "the refusal itself took too long"
    return caught.value


@pytest.mark.parametrize(
    "override, key",
    [
        ("world.number_of_words=1000000000", "number_of_words"),
        ("world.bucket_capacity=1000000000", "bucket_capacity"),
        ("world.word_station_capacity=1000000000", "word_station_capacity"),
        ("world.letter_station_capacity=1000000000", "letter_station_capacity"),
        ("world.n_word_stations=1000000000", "n_word_stations"),
        ("replications=100000000", "replications"),
    ],
)
def test_absurd_counts_are_refused_up_front(override, key):
    error = refused_quickly(key, override)
    assert "limit" in str(error) or "[1, " in str(error)


def test_the_largest_allowed_replications_are_made_lazily():
    started = time.perf_counter()
    replications = specs(f"replications={MAX_REPLICATIONS}", "seed=5")
    assert len(replications) == MAX_REPLICATIONS
    assert time.perf_counter() - started < 5
    assert replications[0].seed == 5 and replications[-1].seed == 5 + MAX_REPLICATIONS - 1
    assert [s.seed for s in replications[2:4]] == [7, 8]
    assert replications.without_seeds({5, 7}).seeds[:2] == [6, 8]


@pytest.mark.parametrize(
    "overrides, match",
    [
        (["learner=multistate_q", "actions=relative", "state=[5]"], r"state\[0\]=5 is invalid"),
        (["motion.lookahead_radii=1e308"], r"motion\.lookahead_radii=1e\+308 is invalid: the kernel refuses"),
        (["motion.reference_dt_s=inf"], r"motion\.reference_dt_s"),
        (["motion.evade_radius_radii=1e308"], r"motion\.evade_radius_radii=1e\+308 is invalid: the kernel"),
    ],
)
def test_tracebacks_became_messages_naming_the_key(overrides, match):
    refused_quickly(match, *overrides)


@pytest.mark.parametrize("kernel_learner", ["true", "false"])
def test_a_state_space_too_large_for_the_kernel_is_refused_on_both_paths(kernel_learner):
    refused_quickly(
        r"state=\['position'\] has 10000000000 = 10,000,000,000 states; at most 2,147,483,647",
        "learner=multistate_q",
        "actions=relative",
        "state=[{name: position, x_cells: 100000, y_cells: 100000}]",
        f"use_kernel_learner={kernel_learner}",
    )


@pytest.mark.parametrize(
    "overrides, match",
    [
        (["learner=stateless_q", "actions=paper_base", "actions.methods=[]"],
         "actions=paper_base has no actions"),
        (["learner=hierarchical_q", "actions=paper_sweep", "actions.sweep.duration_ms=[]"],
         r"actions\.sweep\.duration_ms=\[\] is invalid"),
        (["learner=hierarchical_q", "actions=paper_sweep", "actions.sweep.methods=[]"],
         r"actions\.sweep\.methods=\[\] is invalid"),
        (["motion.stuck_evaluations=1.5"], r"motion\.stuck_evaluations=1\.5 is invalid: must be an integer"),
    ],
)  # fmt: skip
def test_settings_that_ran_under_a_wrong_label_are_refused(overrides, match):
    refused_quickly(match, *overrides)


def test_no_action_set_still_means_the_single_method():
    (spec,) = specs("actions=none", "method=repel")
    assert spec.actions == () and spec.method.name == "repel"
