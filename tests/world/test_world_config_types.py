"""Config values of the wrong type are refused by name before anything runs (issue 13, finding 1 and 12).

A string boolean is the dangerous case: "no", "false" and "off" are truthy, so taken as given they would
switch GoThru or a quirk *on*.
"""

from __future__ import annotations

import pytest
from hydra import compose, initialize_config_dir
from omegaconf import OmegaConf

from ei_framework.api import ConfigError
from ei_framework.cli.conf_dir import conf_dir
from ei_framework.cli.run_config import specs_from_config


def specs(*overrides: str):
    with initialize_config_dir(config_dir=str(conf_dir()), version_base=None):
        cfg = compose("config", overrides=list(overrides))
    return specs_from_config(OmegaConf.to_container(cfg, resolve=True))


@pytest.mark.parametrize(
    "override, key",
    [
        ("world.gothru=no", "world.gothru"),
        ("world.gothru='false'", "world.gothru"),
        ("world.no_interaction=off", "world.no_interaction"),
        ("world.storage_registers_one_empty_cell=nope", "world.storage_registers_one_empty_cell"),
        ("motion.cruise_estimate_quirk='false'", "motion.cruise_estimate_quirk"),
        ("motion.quadtree_wait_quirk=no", "motion.quadtree_wait_quirk"),
        ("motion.stuck_evaluations=1.5", "motion.stuck_evaluations"),
        ("motion.lookahead_radii=abc", "motion.lookahead_radii"),
        ("motion.evade_radius_radii=inf", "motion.evade_radius_radii"),
    ],
)
def test_a_wrongly_typed_value_is_refused_by_its_key(override, key):
    with pytest.raises(ConfigError, match=key.replace(".", r"\.")):
        specs(override)


def test_real_booleans_are_taken():
    (spec,) = specs("world.gothru=true", "motion.quadtree_wait_quirk=false")
    assert spec.world.gothru is True and spec.motion.quadtree_wait_quirk is False
