"""The environment takes ``ei_framework.run``'s overrides and refuses, by key, what it would ignore."""

from __future__ import annotations

import pytest

pytest.importorskip("pettingzoo")

from hydra.errors import ConfigCompositionException

import ei_framework
from ei_framework.api import ConfigError
from ei_framework.env import raw_env


@pytest.mark.parametrize(
    ("overrides", "message"),
    [
        (
            ["learner=stateless_q"],
            r"learner='stateless_q': in ei_framework.env the caller chooses every action",
        ),
        (["learner.action=1"], r"learner='fixed': in ei_framework.env the caller chooses"),
        (["replications=3"], r"replications=3 is not used by ei_framework.env \(allowed: 1\)"),
        (["jobs=2"], r"jobs=2 is not used by ei_framework.env \(allowed: 1\)"),
        (["render=png"], r"render='png' is not used by ei_framework.env \(allowed: none\); pass render_mode"),
    ],
)
def test_what_the_environment_replaces_is_refused(overrides, message):
    with pytest.raises(ConfigError, match=message):
        raw_env(overrides)


@pytest.mark.parametrize(
    "overrides", [["robots=0"], ["dt=5"], ["state=[nowhere]"], ["actions.methods=[{name: x}]"]]
)
def test_invalid_configs_raise_what_ei_framework_run_raises(overrides):
    with pytest.raises(ConfigError) as from_env:
        raw_env(overrides)
    with pytest.raises(ConfigError) as from_run:
        ei_framework.run([*overrides, "learner=multistate_q"] if "state" in overrides[0] else overrides)
    assert str(from_env.value) == str(from_run.value)


def test_hydra_errors_pass_through():
    with pytest.raises(ConfigCompositionException, match="Could not override 'no_such_key'"):
        raw_env(["no_such_key=1"])


def test_state_features_need_no_learner_here_and_size_the_observation():
    plain = raw_env(["actions=paper_base"])
    with_state = raw_env(["actions=paper_base", "state=[position,{name: heading, bins: 8}]"])
    assert with_state.observation_names[len(plain.observation_names) :] == (
        *(f"position[{v}]" for v in range(40)),
        *(f"heading[{v}]" for v in range(8)),
    )
    assert with_state.observation_space("robot_0").shape == (len(plain.observation_names) + 48,)
    assert plain.action_space("robot_0").n == 5
    assert raw_env([]).action_space("robot_0").n == 1  # no action set: the configured method alone


def test_nearest_obstacles_sets_the_obstacle_slots():
    names = raw_env([], nearest_obstacles=1).observation_names
    assert [n for n in names if n.startswith("obstacle")] == [
        "obstacle0_distance",
        "obstacle0_bearing",
        "obstacle0_robot",
        "obstacle0_bucket",
        "obstacle0_wall",
    ]
    with pytest.raises(ValueError, match="nearest_obstacles=-1 is invalid"):
        raw_env([], nearest_obstacles=-1)
