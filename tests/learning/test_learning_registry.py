"""Registries fail loudly and name what is wrong: duplicates, wrong bases, bad Params, unknown names."""

from __future__ import annotations

from dataclasses import dataclass

import pytest

from ei_framework.api import (
    LEARNERS,
    REWARDS,
    STATE_FEATURES,
    ConfigError,
    Learner,
    PluginError,
    Registry,
    build_params,
)


class Base:
    pass


@pytest.fixture
def registry():
    # A registry of its own, so nothing here leaks into the real ones.
    return Registry("widget", Base)


def widget(name="W"):
    @dataclass(frozen=True)
    class Params:
        rate: float = 0.5
        count: int = 3
        flag: bool = False
        label: str = "x"

        def validate(self):
            if self.rate > 1:
                raise ValueError(f"rate={self.rate} is invalid: must be <= 1")

    return type(name, (Base,), {"Params": Params, "__module__": "widgets"})


def test_registered_class_is_found_and_named(registry):
    cls = registry.register("spinner")(widget("Spinner"))
    assert registry.get("spinner") is cls
    assert cls.plugin_name == "spinner"
    assert registry.names() == ["spinner"]


def test_duplicate_name_names_both_classes(registry):
    registry.register("spinner")(widget("Spinner"))
    with pytest.raises(PluginError, match="spinner") as raised:
        registry.register("spinner")(widget("Whirler"))
    assert "widgets.Spinner" in str(raised.value)
    assert "widgets.Whirler" in str(raised.value)


def test_registering_the_same_class_twice_is_harmless(registry):
    cls = widget("Spinner")
    registry.register("spinner")(cls)
    registry.register("spinner")(cls)
    assert registry.get("spinner") is cls


def test_wrong_base_class_is_a_plugin_error(registry):
    stray = type("Stray", (), {"Params": widget().Params})
    with pytest.raises(PluginError, match=r"must be a subclass of .*Base"):
        registry.register("stray")(stray)
    with pytest.raises(PluginError, match="subclass"):
        registry.register("function")(lambda: None)


def test_params_must_be_a_dataclass(registry):
    class NotData:
        rate = 0.5

    with pytest.raises(PluginError, match=r"Params must be a dataclass"):
        registry.register("plain")(type("Plain", (Base,), {"Params": NotData}))
    with pytest.raises(PluginError, match=r"Params must be a dataclass"):
        registry.register("bare")(type("Bare", (Base,), {}))


def test_name_must_be_an_identifier(registry):
    with pytest.raises(PluginError, match="identifier"):
        registry.register("two words")


def test_unknown_name_lists_the_allowed_ones(registry):
    registry.register("spinner")(widget("Spinner"))
    registry.register("gear")(widget("Gear"))
    with pytest.raises(ConfigError, match=r"unknown widget 'spoke'; allowed: gear, spinner"):
        registry.get("spoke")


def test_real_registries_list_the_built_ins():
    with pytest.raises(ConfigError) as raised:
        LEARNERS.get("sarsa")
    for name in ("fixed", "hierarchical_q", "multistate_q", "random", "stateless_q"):
        assert name in str(raised.value)
    assert "ei" in REWARDS.names()
    assert {"position", "heading", "task"} <= set(STATE_FEATURES.names())
    assert all(issubclass(cls, Learner) for _, cls in LEARNERS.items())


def test_build_params_accepts_yaml_values(registry):
    cls = registry.register("spinner")(widget("Spinner"))
    params = build_params(cls, "widget", {"rate": 1, "count": 4, "flag": True, "label": "y"})
    assert (params.rate, params.count, params.flag, params.label) == (1.0, 4, True, "y")
    assert isinstance(params.rate, float)
    assert build_params(cls, "widget", {}) == cls.Params()


def test_build_params_unknown_key_names_it_and_the_allowed_ones(registry):
    cls = registry.register("spinner")(widget("Spinner"))
    with pytest.raises(ConfigError, match=r"widget\.speed: unknown parameter of widget 'spinner'") as raised:
        build_params(cls, "widget", {"speed": 2})
    assert "allowed: count, flag, label, rate" in str(raised.value)


@pytest.mark.parametrize(
    ("key", "value", "expected"),
    [
        ("rate", "fast", "a number"),
        ("rate", True, "a number"),
        ("count", 2.5, "an integer"),
        ("count", False, "an integer"),
        ("flag", 1, "true or false"),
        ("label", 3, "a string"),
    ],
)
def test_build_params_wrong_type_names_the_key(registry, key, value, expected):
    cls = registry.register("spinner")(widget("Spinner"))
    with pytest.raises(ConfigError, match=rf"widget\.{key}: expected {expected}, got {value!r}"):
        build_params(cls, "widget", {key: value})


def test_build_params_validation_failure_names_the_key(registry):
    cls = registry.register("spinner")(widget("Spinner"))
    with pytest.raises(ConfigError, match=r"widget\.rate=2.0 is invalid"):
        build_params(cls, "widget", {"rate": 2})
