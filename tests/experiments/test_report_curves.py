"""ei-report --curves: letters placed, mean EI and choice shares over time from the records' timelines."""

from __future__ import annotations

import pytest

from ei_framework.cli.report import main as report
from ei_framework.report.curves import bin_values, learning_curves
from ei_framework.results_file import write_jsonl_atomically


def _bin(t0, a, b):
    """A timeline bin: action ``a`` and ``b`` as (times chosen, mean cost)."""
    actions = {}
    if a[0]:
        actions["a"] = {"chosen": a[0], "mean_cost": a[1]}
    if b[0]:
        actions["b"] = {"chosen": b[0], "mean_cost": b[1]}
    return {"t0_s": t0, "actions": actions}


def _record(seed, timeline, robots=10, rho=0.5, letters=None):
    return {
        "robots": robots,
        "seed": seed,
        "method": "stateless_q(ab)",
        "letters_placed_window": 1,
        "letters_timeline_bin_s": 60.0,
        "letters_timeline": letters or [],
        "learning": {"actions": ["a", "b"], "timeline_bin_s": 60.0, "timeline": timeline},
        "config": {"robots": robots, "seed": 0, "duration": 120.0, "window": 60.0, "learner": {"rho": rho}},
    }


def test_a_bin_weights_each_actions_cost_by_its_choices():
    ((t0, ei, shares),) = bin_values([_bin(0.0, (3, 0.5), (1, 0.9))], ["a", "b"])
    assert t0 == 0.0 and ei == pytest.approx((3 * 0.5 + 1 * 0.9) / 4)
    assert shares == {"a": 0.75, "b": 0.25}
    assert bin_values([_bin(60.0, (0, 0), (0, 0))], ["a", "b"]) == []  # a bin without choices is no point


def test_curves_average_runs_of_one_setting_and_keep_other_settings_apart(tmp_path):
    write_jsonl_atomically(
        tmp_path / "j" / "results.jsonl",
        [
            _record(0, [_bin(0.0, (3, 0.5), (1, 0.9)), _bin(60.0, (4, 0.4), (0, 0))]),
            _record(1, [_bin(0.0, (1, 0.5), (1, 0.7)), _bin(60.0, (2, 0.2), (2, 0.6))]),
        ],
    )
    write_jsonl_atomically(
        tmp_path / "k" / "results.jsonl", [_record(0, [_bin(0.0, (1, 0.1), (0, 0))], rho=0.9)]
    )
    curves = {c.label: c for c in learning_curves(tmp_path)}
    assert set(curves) == {"stateless_q(ab) [learner.rho=0.5]", "stateless_q(ab) [learner.rho=0.9]"}
    curve = curves["stateless_q(ab) [learner.rho=0.5]"]
    assert curve.seeds == [0, 1]
    assert curve.ei[0.0] == pytest.approx([0.6, 0.6]) and curve.ei[60.0] == pytest.approx([0.4, 0.4])
    assert curve.shares["a"][60.0] == [1.0, 0.5] and curve.shares["b"][0.0] == [0.25, 0.5]
    assert not curve.letters  # these records carry no letters


def test_the_command_draws_curves_png(tmp_path, capsys):
    write_jsonl_atomically(
        tmp_path / "j" / "results.jsonl",
        [_record(s, [_bin(0.0, (3, 0.5), (1, 0.9)), _bin(60.0, (2, 0.4), (1, 0.3))]) for s in (0, 1)],
    )
    assert report([str(tmp_path), "--curves"]) == 0
    assert "2 seeds per curve" in capsys.readouterr().out
    assert (tmp_path / "curves.png").stat().st_size > 10_000


def test_letters_per_bin_are_averaged_over_seeds_also_without_learning(tmp_path):
    fixed = {**_record(0, [], letters=[4, 6, 0]), "method": "original", "learning": None}
    write_jsonl_atomically(
        tmp_path / "j" / "results.jsonl", [fixed, {**fixed, "seed": 1, "letters_timeline": [2, 2, 8]}]
    )
    (curve,) = learning_curves(tmp_path)
    assert curve.label == "original" and curve.actions == [] and not curve.ei
    assert dict(curve.letters) == {0.0: [4.0, 2.0], 60.0: [6.0, 2.0], 120.0: [0.0, 8.0]}
    assert report([str(tmp_path), "--curves"]) == 0  # one panel: letters only


def test_a_folder_without_timelines_is_refused(tmp_path, capsys):
    record = {**_record(0, []), "letters_timeline": None, "letters_timeline_bin_s": None}
    write_jsonl_atomically(tmp_path / "j" / "results.jsonl", [record])
    assert report([str(tmp_path), "--curves"]) == 2
    assert "has a letters or learning timeline" in capsys.readouterr().err
