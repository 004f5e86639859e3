"""greedy_reference as a plugin: listed with its parameters, configured from Params, the default of
world=greedy, and refused before any simulation on a world without a waypoint graph (and the simple world's
allocators on the greedy world)."""

from __future__ import annotations

import dataclasses
import json

import pytest
from hydra import compose, initialize_config_dir
from omegaconf import OmegaConf

from ei_framework.api import ALLOCATORS, AllocatorView, ConfigError, WaypointView, build_params
from ei_framework.cli.conf_dir import conf_dir
from ei_framework.cli.plugins_list import main as ei_plugins
from ei_framework.cli.run_config import specs_from_config
from ei_framework.sim.simulation import Simulation
from tests.allocators.greedy_scene import FakeView, Scene
from tests.sim.simkit import make_spec

PARAMS = {
    "queue_gap_robot_diameters": 5.0,
    "queue_power": 2.0,
    "random_move_robot_radii": 1.0,
    "random_move_margin_robot_radii": 8.0,
    "lose_request_on_failed_pickup": True,
}


def composed(*overrides: str) -> dict:
    with initialize_config_dir(config_dir=str(conf_dir()), version_base="1.3"):
        cfg = compose("config", overrides=list(overrides))
    plain = OmegaConf.to_container(cfg, resolve=True)
    plain.pop("hydra", None)
    return plain


def test_ei_plugins_lists_it_with_its_parameters(capsys):
    assert ei_plugins(["--json", "--kind", "allocator"]) == 0
    (entry,) = [
        e for e in json.loads(capsys.readouterr().out)["allocator"] if e["name"] == "greedy_reference"
    ]
    assert {p["name"]: p["default"] for p in entry["params"]} == PARAMS
    assert entry["class"] == "ei_plugins.allocators.greedy_reference.GreedyReference"
    assert entry["doc"].startswith("The reference greedy world's allocator")


def test_its_config_node_is_generated_from_params():
    node = composed("allocator=greedy_reference", "allocator.queue_power=1")["allocator"]
    assert node == {"name": "greedy_reference", **PARAMS, "queue_power": 1}
    assert dataclasses.asdict(ALLOCATORS.get("greedy_reference").Params()) == PARAMS


def test_a_run_refuses_it_on_the_simple_world_before_anything_is_simulated():
    with pytest.raises(
        ConfigError, match=r"allocator=greedy_reference does not fit world.layout=storage_grid"
    ):
        specs_from_config(composed("allocator=greedy_reference"))
    with pytest.raises(ConfigError) as caught:
        specs_from_config(composed("allocator=greedy_reference"))
    assert "only world=greedy (world.layout=waypoints) has" in str(caught.value)
    assert "allowed allocators with world.layout=storage_grid: greedy, simple" in str(caught.value)


@pytest.mark.parametrize("allocator", ["simple", "greedy"])
def test_the_greedy_world_refuses_the_simple_worlds_allocators(allocator):
    with pytest.raises(ConfigError) as caught:
        specs_from_config(composed("world=greedy", f"allocator={allocator}"))
    message = str(caught.value)
    assert message.startswith(f"allocator={allocator} does not fit world.layout=waypoints")
    assert message.endswith("allowed allocators with world.layout=waypoints: greedy_reference")


def test_the_greedy_world_runs_it_by_default_with_its_driver_and_warm_up():
    (spec,) = specs_from_config(composed("world=greedy"))
    assert spec.allocator.name == "greedy_reference"
    assert spec.world.layout == "waypoints"
    assert spec.warmup_s == 400.0
    assert (spec.motion.lookahead_radii, spec.motion.evade_radius_radii) == (2.3, 2.3)
    assert (spec.motion.evade_wait_probability, spec.motion.evade_exit_probability) == (0.9, 0.75)
    assert (spec.motion.lookahead_floor_radii, spec.motion.horizon_floor_s) == (2.3, 0.05)
    assert spec.motion.arrival_first and spec.motion.evade_renews_commitment


def test_a_spec_built_by_hand_is_refused_when_the_allocator_is_made():
    # The simple world's state is an AllocatorView but no WaypointView.
    with pytest.raises(ConfigError, match="needs world=greedy"):
        Simulation(make_spec(allocator="greedy_reference", robots=2, duration_s=1.0, window_s=1.0))


def test_the_fake_greedy_view_is_both_views():
    view = FakeView(Scene(robots=[(100.0, 100.0)], spots=[(145.0, 150.0)], buckets=[0]))
    assert isinstance(view, AllocatorView) and isinstance(view, WaypointView)


@pytest.mark.parametrize("key", [k for k, v in PARAMS.items() if not isinstance(v, bool)])
def test_bad_parameters_are_refused_by_their_key(key):
    cls = ALLOCATORS.get("greedy_reference")
    with pytest.raises(ConfigError, match=rf"allocator\.{key}=-1.0: must be a finite number >= 0"):
        build_params(cls, "allocator", {key: -1.0})
