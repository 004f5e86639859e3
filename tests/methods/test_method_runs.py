"""Each method drives a whole warehouse run through its Hydra config, as ``ei-run method=<name>`` does."""

from __future__ import annotations

from typing import Any

import pytest
from hydra import compose, initialize_config_dir
from omegaconf import OmegaConf

from ei_framework.cli.conf_dir import conf_dir
from ei_framework.cli.run_config import specs_from_config
from ei_framework.sim.simulation import Simulation
from tests.methods.methodkit import BUILTIN
from tests.sim.simkit import comparable

REFLEX = [
    "original",
    "best_evade",
    "repel",
    "north",
    "east",
    "south",
    "west",
    "left",
    "right",
    "forward",
    "back",
]
DIRECTIONS = ["north", "east", "south", "west", "left", "right", "forward", "back"]
# Those that keep the warehouse working; the fixed directions, repel and aggression jam a 20-robot
# warehouse within a minute (as the paper finds for the reactive methods, section 4.1.3).
PRODUCTIVE = ["original", "best_evade", "noise", "dynamic_window"]


def summary(name: str, *overrides: str) -> dict[str, Any]:
    with initialize_config_dir(config_dir=str(conf_dir()), version_base=None):
        cfg = compose(
            "config", overrides=[f"method={name}", "robots=20", "duration=60", "window=30", *overrides]
        )
    (spec,) = specs_from_config(OmegaConf.to_container(cfg, resolve=True))
    return Simulation(spec).run()


def test_every_method_has_a_config_naming_it():
    for name in BUILTIN:
        with initialize_config_dir(config_dir=str(conf_dir()), version_base=None):
            cfg = compose("config", overrides=[f"method={name}"])
        assert cfg.method.name == name


@pytest.mark.parametrize("name", BUILTIN)
def test_a_minute_of_warehouse_completes(name):
    result = summary(name)
    assert result["sim_seconds"] == pytest.approx(60.0, abs=1e-6)
    default_ms = 500 if name in DIRECTIONS else 200
    assert result["method"] == (name if name == "original" else f"{name}({default_ms}ms)")
    assert result["conflicts"] > 0
    if name in PRODUCTIVE:
        assert result["letters_placed"] > 0


@pytest.mark.parametrize("name", REFLEX)
def test_use_reflexes_does_not_change_the_run(name):
    with_reflexes = summary(name, "use_reflexes=true")
    in_python = summary(name, "use_reflexes=false")
    assert with_reflexes["python_decisions"] == 0
    assert in_python["python_decisions"] == in_python["conflicts"] > 0
    assert comparable(with_reflexes, "python_decisions") == comparable(in_python, "python_decisions")
