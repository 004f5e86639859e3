"""One source of plugin defaults: every composed plugin node is its Params, as ei-plugins shows them."""

from __future__ import annotations

import dataclasses
import json

import pytest
from hydra import compose, initialize_config_dir
from omegaconf import OmegaConf

from ei_framework.cli.conf_dir import conf_dir
from ei_framework.cli.plugin_configs import GROUPS
from ei_framework.cli.plugins_list import main as ei_plugins
from ei_framework.cli.run_config import specs_from_config

PLUGINS = [(group, name) for group, registry in GROUPS.items() for name in registry.names()]


def _composed(*overrides: str) -> dict:
    with initialize_config_dir(config_dir=str(conf_dir()), version_base="1.3"):
        cfg = compose("config", overrides=list(overrides))
    return OmegaConf.to_container(cfg, resolve=True)


@pytest.mark.parametrize(("group", "name"), PLUGINS, ids=lambda v: str(v))
def test_choosing_a_plugin_composes_exactly_its_params_defaults(group, name):
    node = _composed(f"{group}={name}")[group]
    params = GROUPS[group].get(name).Params()  # the dataclass's own defaults, nothing else
    assert node == {"name": name, **dataclasses.asdict(params)}


def test_ei_plugins_shows_the_defaults_a_run_uses(capsys):
    assert ei_plugins(["--json"]) == 0
    listing = json.loads(capsys.readouterr().out)
    for group in GROUPS:
        for entry in listing[group]:
            node = _composed(f"{group}={entry['name']}")[group]
            assert {p["name"]: p["default"] for p in entry["params"]} == {
                k: v for k, v in node.items() if k != "name"
            }, entry["name"]


def test_no_yaml_restates_a_plugins_defaults():
    for group in GROUPS:
        assert not list((conf_dir() / group).glob("*.yaml")), group


def test_a_line_still_overrides_and_the_command_line_overrides_the_line():
    line = _composed("+experiment=fig2", "line=noise_20")["method"]
    assert line == {"name": "noise", "duration_ms": 20, "spread_deg": 45.0}
    command = _composed("+experiment=fig2", "line=noise_20", "method.spread_deg=10")["method"]
    assert command == {"name": "noise", "duration_ms": 20, "spread_deg": 10}
    (spec,) = specs_from_config({**_composed("+experiment=fig2", "line=noise_20"), "replications": 1})
    assert spec.method.params.duration_ms == 20.0 and spec.method.params.spread_deg == 45.0
