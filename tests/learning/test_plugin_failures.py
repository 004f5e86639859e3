"""A plugin that fails while a run is simulated is named in the error; a broken outside package is skipped."""

from __future__ import annotations

from dataclasses import dataclass
from importlib.metadata import EntryPoint

import pytest

from ei_framework.api import METHODS, ConfigError, Learner, PluginError, PluginFailure, register_learner
from ei_framework.api import registry as registry_module
from ei_framework.cli.run_config import configured_action_set
from ei_framework.sim.motion import MotionConfig
from ei_framework.sim.run_spec import PluginChoice, RunSpec
from ei_framework.sim.simulation import Simulation
from ei_framework.world.config import WorldConfig


@register_learner("test_returns_given_action")
class ReturnsGivenAction(Learner):
    """Always ``answer``, whatever it is: the test's stand-in for a learner with an indexing bug."""

    @dataclass(frozen=True)
    class Params:
        answer: int = 0
        fail_in_update: bool = False

    def choose(self, robot: int, state: int) -> int:
        return self.params.answer

    def update(self, robot: int, action: int, cost: float, state: int, next_state: int) -> None:
        if self.params.fail_in_update:
            raise ZeroDivisionError("division by zero")


def _spec(answer: int, fail_in_update: bool = False) -> RunSpec:
    params = ReturnsGivenAction.Params(answer=answer, fail_in_update=fail_in_update)
    return RunSpec(
        world=WorldConfig(),
        motion=MotionConfig(),
        allocator=PluginChoice("simple", None),
        method=PluginChoice("original", None),
        learner=PluginChoice("test_returns_given_action", params),
        actions=configured_action_set("paper_base"),  # five actions: indices 0..4
        actions_name="paper_base",
        robots=10,
        duration_s=30.0,
        window_s=10.0,
    )


@pytest.mark.parametrize("answer", [5, -1])
def test_an_out_of_range_action_names_the_learner_and_the_allowed_indices(answer):
    # -1 would otherwise silently pick the last action (aggression).
    with pytest.raises(PluginFailure) as raised:
        Simulation(_spec(answer)).run()
    message = str(raised.value)
    assert "learner 'test_returns_given_action': choose(robot=" in message
    assert f"returned {answer}, not an action index; allowed: 0..4 (0 original, 1 best_evade(20ms)" in message


def test_an_in_range_action_runs():
    record = Simulation(_spec(4)).run()
    assert record["learning"]["per_action_window"].keys() == {"aggression(20ms)"}


def test_an_exception_in_update_names_the_learner_and_the_call():
    with pytest.raises(
        PluginFailure,
        match=r"learner 'test_returns_given_action' \(.*ReturnsGivenAction\): "
        r"update\(robot=\d+\) raised ZeroDivisionError: division by zero",
    ):
        Simulation(_spec(0, fail_in_update=True)).run()


def test_an_exception_in_respond_names_the_method(monkeypatch):
    original = METHODS.get("repel")

    def broken(self, conflict):
        raise KeyError("heading")

    monkeypatch.setattr(original, "respond", broken)
    with pytest.raises(
        PluginFailure, match=r"method 'repel' \(.*\): respond\(robot=\d+, t=.* s\) raised KeyError"
    ):
        Simulation(_spec(2)).run()  # 2: repel(20ms)


def _fake_entry_points(entries):
    def entry_points(group):
        assert group == registry_module.ENTRY_POINT_GROUP
        return entries

    return entry_points


def test_a_broken_outside_package_is_reported_and_skipped(monkeypatch, capsys):
    entries = [
        EntryPoint("builtin", "ei_plugins", registry_module.ENTRY_POINT_GROUP),
        EntryPoint("broken_pkg", "no_such_module_ei_test", registry_module.ENTRY_POINT_GROUP),
    ]
    monkeypatch.setattr(registry_module, "entry_points", _fake_entry_points(entries))
    monkeypatch.setattr(registry_module, "_loaded", False)
    monkeypatch.setattr(registry_module, "BROKEN_PACKAGES", {})
    registry_module.load_plugins()
    err = capsys.readouterr().err
    assert "plugin package 'broken_pkg' (no_such_module_ei_test) failed to import" in err
    assert "its plugins are skipped" in err
    assert METHODS.get("repel").plugin_name == "repel"  # the rest still works
    with pytest.raises(ConfigError) as raised:
        METHODS.get("zigzag")  # a run that wants the broken package's plugin is refused, with the reason
    assert "unknown method 'zigzag'" in str(raised.value)
    assert "plugin package 'broken_pkg' failed to import (ModuleNotFoundError" in str(raised.value)


def test_a_broken_builtin_package_still_stops(monkeypatch):
    entries = [EntryPoint("builtin", "no_such_builtin_ei_test", registry_module.ENTRY_POINT_GROUP)]
    monkeypatch.setattr(registry_module, "entry_points", _fake_entry_points(entries))
    monkeypatch.setattr(registry_module, "_loaded", False)
    with pytest.raises(PluginError, match="plugin package 'builtin'"):
        registry_module.load_plugins()
