"""ei-plugins on the built-in plugins: text and JSON listings, kind filters, the unknown-kind error."""

from __future__ import annotations

import dataclasses
import json
import math

import pytest

from ei_framework.cli.plugins_list import KINDS, main, parameters_of


def listing(capsys, *argv: str) -> dict:
    assert main(["--json", *argv]) == 0
    return json.loads(capsys.readouterr().out)


def entry(data: dict, kind: str, name: str) -> dict:
    (found,) = [e for e in data[kind] if e["name"] == name]
    return found


def test_json_lists_every_kind_with_the_builtins(capsys):
    data = listing(capsys)
    assert list(data) == ["allocator", "method", "learner", "reward", "state_feature"]
    names = {kind: {e["name"] for e in entries} for kind, entries in data.items()}
    assert {"simple", "greedy"} <= names["allocator"]
    assert {"original", "repel", "best_evade", "noise", "aggression"} <= names["method"]
    assert {"fixed", "stateless_q", "hierarchical_q", "multistate_q"} <= names["learner"]
    assert "ei" in names["reward"]
    assert {"position", "heading", "task"} <= names["state_feature"]
    for entries in data.values():
        assert [e["name"] for e in entries] == sorted(e["name"] for e in entries)


def test_original_with_its_parameter_doc_and_origin(capsys):
    original = entry(listing(capsys, "--kind", "method"), "method", "original")
    assert original["params"] == [
        {"name": "commit_s", "type": "float | None", "default": None, "required": False}
    ]
    assert original["doc"].startswith("Reference evade")
    assert original["class"] == "ei_plugins.methods.original.Original"
    assert original["module"] == "ei_plugins.methods.original"
    assert original["distribution"] == "ei-framework"


def test_stateless_q_with_rho_and_epsilon_defaults(capsys):
    stateless_q = entry(listing(capsys, "--kind", "learner"), "learner", "stateless_q")
    assert stateless_q["params"] == [
        {"name": "rho", "type": "float", "default": 0.5, "required": False},
        {"name": "epsilon", "type": "float", "default": 0.1, "required": False},
    ]
    assert stateless_q["params_doc"].startswith("Attributes: rho: learning rate")
    assert stateless_q["distribution"] == "ei-framework"


def test_a_plugin_without_parameters_lists_none(capsys):
    ei = entry(listing(capsys, "--kind", "reward"), "reward", "ei")
    assert ei["params"] == []
    assert "(no parameters)" in _text(capsys, "--kind", "reward")


def _text(capsys, *argv: str) -> str:
    assert main(list(argv)) == 0
    return capsys.readouterr().out


def test_text_listing_shows_parameters_doc_and_origin(capsys):
    text = _text(capsys, "--kind", "method", "--kind", "learner")
    assert text.startswith("method (")
    assert "\nlearner (" in text
    assert "allocator (" not in text
    assert "  original  Reference evade" in text
    assert "      from ei-framework " in text
    assert "      commit_s: float | None = None" in text
    assert "      rho: float = 0.5" in text
    assert "      epsilon: float = 0.1" in text


@pytest.mark.parametrize("spelling", ["state_feature", "state-feature", "State Feature"])
def test_kind_spellings(capsys, spelling):
    data = listing(capsys, "--kind", spelling)
    assert list(data) == ["state_feature"]
    heading = entry(data, "state_feature", "heading")
    assert heading["params"] == [{"name": "bins", "type": "int", "default": 40, "required": False}]


def test_unknown_kind_exits_2_listing_the_allowed_kinds(capsys):
    with pytest.raises(SystemExit) as exit_info:
        main(["--kind", "methods"])
    assert exit_info.value.code == 2
    err = capsys.readouterr().err
    assert "unknown kind 'methods'" in err
    assert "allowed kinds: " + ", ".join(KINDS) in err


def test_parameters_of_required_factory_and_non_finite_defaults_stay_json():
    @dataclasses.dataclass(frozen=True)
    class Params:
        bins: int
        cells: tuple = dataclasses.field(default_factory=lambda: (4, 6))
        horizon_s: float = math.inf

    rows = parameters_of(Params)
    assert rows == [
        {"name": "bins", "type": "int", "default": None, "required": True},
        {"name": "cells", "type": "tuple", "default": [4, 6], "required": False},
        {"name": "horizon_s", "type": "float", "default": "inf", "required": False},
    ]
    json.dumps(rows, allow_nan=False)
