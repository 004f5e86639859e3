"""ei-run's config checks for learning: bad learner, action-set and state settings fail before simulating."""

from __future__ import annotations

import dataclasses

import pytest

from ei_framework.api import METHODS, ConfigError
from ei_framework.cli.run_config import specs_from_config
from ei_framework.sim.simulation import Simulation
from tests.learning.learnkit import composed_config


def specs(*overrides):
    return specs_from_config(composed_config(*overrides))


# Paper action sets: (config name, number of actions, method classes in first-appearance order).
PAPER_SETS = {
    "paper_base": (5, ["original", "best_evade", "repel", "noise", "aggression"]),
    "paper_auc": (5, ["original", "best_evade", "repel", "noise", "aggression"]),
    "paper_auc_be2000": (5, ["original", "best_evade", "repel", "noise", "aggression"]),
    "paper_learned": (4, ["repel", "noise", "aggression", "best_evade"]),
    "paper_sweep": (4 * 16, ["repel", "noise", "aggression", "best_evade"]),
    "absolute": (4, ["north", "east", "south", "west"]),
    "relative": (4, ["left", "right", "forward", "back"]),
}


@pytest.mark.parametrize("name", sorted(PAPER_SETS))
def test_paper_action_sets_are_accepted(name):
    size, classes = PAPER_SETS[name]
    missing = sorted(set(classes) - set(METHODS.names()))
    if missing:
        pytest.skip(f"coordination method(s) {', '.join(missing)} not registered yet")
    (spec,) = specs("learner=hierarchical_q", f"actions={name}")
    assert spec.actions_name == name
    assert len(spec.actions) == size
    assert list(dict.fromkeys(c.name for c in spec.actions)) == classes
    assert len(set(spec.actions)) == size, "every action of a paper set differs"


def test_paper_sets_carry_the_papers_parameters():
    def durations(name):
        return [(c.name, getattr(c.params, "duration_ms", None)) for c in specs(f"actions={name}")[0].actions]

    assert durations("paper_auc") == [
        ("original", None),
        ("best_evade", 200.0),
        ("repel", 200.0),
        ("noise", 500.0),
        ("aggression", 2000.0),
    ]
    assert dict(durations("paper_auc_be2000"))["best_evade"] == 2000.0
    assert durations("paper_learned") == [
        ("repel", 700.0),
        ("noise", 540.0),
        ("aggression", 500.0),
        ("best_evade", 600.0),
    ]
    assert {d for _, d in durations("paper_base")} == {None, 20.0}
    assert {d for _, d in durations("absolute")} == {500.0}
    sweep = durations("paper_sweep")
    assert sweep[0] == ("repel", 20.0) and sweep[-1] == ("best_evade", 2000.0)


def test_no_action_set_means_the_method_alone():
    (spec,) = specs("method=repel", "method.duration_ms=300")
    assert spec.actions == () and spec.actions_name == "none"
    assert spec.learner.name == "fixed"
    assert spec.method.name == "repel" and spec.method.params.duration_ms == 300.0


@pytest.mark.parametrize("learner", ["stateless_q", "hierarchical_q", "fixed", "random"])
def test_state_with_a_stateless_learner_is_rejected(learner):
    with pytest.raises(ConfigError, match=rf"state=\['position'\] has no effect with learner={learner}"):
        specs(f"learner={learner}", "actions=absolute", "state=[position]")


def test_state_with_multistate_q_is_accepted_in_order():
    (spec,) = specs("learner=multistate_q", "actions=relative", "state=[heading,position]")
    assert [c.name for c in spec.state] == ["heading", "position"]
    assert spec.state[1].params.x_cells == 10 and spec.state[1].params.y_cells == 4
    assert spec.state[0].params.bins == 40


def test_repeated_state_feature_is_rejected():
    with pytest.raises(ConfigError, match="may appear only once"):
        specs("learner=multistate_q", "actions=absolute", "state=[position,position]")


def test_unknown_state_feature_lists_the_allowed_ones():
    with pytest.raises(ConfigError, match=r"state\[0\]\.name: unknown state feature 'colour'.*heading"):
        specs("learner=multistate_q", "actions=absolute", "state=[colour]")


def test_unknown_actions_key_is_rejected():
    with pytest.raises(ConfigError, match=r"actions\.extra: unknown key; allowed: name, methods, sweep"):
        specs("actions=absolute", "+actions.extra=1")


def test_sweep_needs_exactly_methods_and_durations():
    with pytest.raises(
        ConfigError, match=r"actions\.sweep must have exactly the keys methods and duration_ms"
    ):
        specs("actions=paper_sweep", "~actions.sweep.duration_ms")


def test_unknown_method_in_an_action_set_names_its_position():
    with pytest.raises(ConfigError, match=r"actions\.methods\[1\]\.name: unknown method 'teleport'.*repel"):
        specs("learner=random", "actions.methods=[{name: repel, duration_ms: 200}, {name: teleport}]")


def test_bad_method_parameter_in_an_action_set_names_its_position():
    with pytest.raises(ConfigError, match=r"actions\.methods\[0\]\.duration_ms"):
        specs("learner=random", "actions.methods=[{name: repel, duration_ms: fast}]")


def test_duplicate_actions_are_rejected_before_simulating():
    with pytest.raises(ConfigError, match=r"actions\.methods\[2\].*actions\.methods\[0\].*repel"):
        specs(
            "learner=random",
            "actions.methods=[{name: repel, duration_ms: 200}, {name: noise},"
            " {name: repel, duration_ms: 200.0}]",
        )


def test_same_method_other_parameter_is_a_different_action():
    (spec,) = specs(
        "learner=random", "actions.methods=[{name: repel, duration_ms: 200}, {name: repel, duration_ms: 300}]"
    )
    assert len(spec.actions) == 2


def test_duplicate_labels_from_different_parameters_are_a_config_error():
    # original's label does not show its commitment, so two commitments give two actions with one label.
    (spec,) = specs("learner=random", "actions.methods=[{name: original}, {name: original, commit_s: 0.5}]")
    assert len(spec.actions) == 2
    with pytest.raises(ConfigError, match=r"actions: the action set lists original more than once"):
        Simulation(dataclasses.replace(spec, robots=2))


def test_fixed_index_beyond_the_action_set_is_a_config_error():
    (spec,) = specs("learner=fixed", "learner.action=5", "actions=absolute")
    with pytest.raises(ConfigError, match=r"learner\.action=5 .*the action set has 4 action"):
        Simulation(dataclasses.replace(spec, robots=2))


@pytest.mark.parametrize(
    ("override", "key"),
    [
        ("learner.rho=2", "learner.rho"),
        ("learner.epsilon=-1", "learner.epsilon"),
        ("+learner.alpha=1", "learner.alpha"),
    ],
)
def test_bad_learner_parameter_names_the_key(override, key):
    with pytest.raises(ConfigError, match=key.replace(".", r"\.")):
        specs("learner=stateless_q", "actions=paper_base", override)


def test_unknown_learner_lists_the_allowed_ones():
    cfg = composed_config("learner=stateless_q")
    cfg["learner"] = {"name": "sarsa"}
    with pytest.raises(ConfigError, match=r"learner\.name: unknown learner 'sarsa'; allowed: .*multistate_q"):
        specs_from_config(cfg)


def test_use_kernel_learner_is_a_checked_flag():
    (on,) = specs("learner=stateless_q", "actions=paper_base")
    assert on.use_kernel_learner is True
    (off,) = specs("learner=stateless_q", "actions=paper_base", "use_kernel_learner=false")
    assert off.use_kernel_learner is False
    assert not Simulation(off).coordinator.kernel_learner
    with pytest.raises(ConfigError, match="use_kernel_learner=3 is invalid: must be true or false"):
        specs("use_kernel_learner=3")
