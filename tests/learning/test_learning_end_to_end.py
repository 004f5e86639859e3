"""``ei-run`` end to end with learning: short runs complete and report per-action EI in results.jsonl.

All runs start together (one module fixture) so the suite pays for one process start-up, not six.
"""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

# Importing the kernel here lets an editable install finish any rebuild once, before six processes start.
import ei_framework._kernel  # noqa: F401

SHORT = ["robots=20", "duration=60", "window=30", "hydra.run.dir=."]

RUNS = {
    "stateless_paper_base": ["learner=stateless_q", "actions=paper_base"],
    "hierarchical_paper_sweep": ["learner=hierarchical_q", "actions=paper_sweep"],
    "multistate_absolute_position": ["learner=multistate_q", "actions=absolute", "state=[position]"],
    "repel_200": ["method=repel", "method.duration_ms=200"],
    "fixed_index_too_large": ["learner=fixed", "learner.action=7"],
    "duplicate_actions": [
        "learner=random",
        "actions.methods=[{name: repel, duration_ms: 200}, {name: repel, duration_ms: 200}]",
    ],
}


def ei_run() -> str:
    beside = Path(sys.executable).with_name("ei-run")
    found = str(beside) if beside.exists() else shutil.which("ei-run")
    if found is None:
        pytest.fail("ei-run is not installed beside the interpreter or on PATH")
    return found


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    started = {}
    for name, overrides in RUNS.items():
        cwd = tmp_path_factory.mktemp(name)
        process = subprocess.Popen(
            [ei_run(), *SHORT, *overrides], cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
        )
        started[name] = (cwd, process)
    done = {}
    for name, (cwd, process) in started.items():
        try:
            out, err = process.communicate(timeout=300)
        except subprocess.TimeoutExpired:
            process.kill()
            out, err = process.communicate()
            pytest.fail(f"ei-run {name} timed out:\n{err[-2000:]}")
        done[name] = (cwd, process.returncode, out, err)
    return done


def record(runs, name):
    cwd, code, _, err = runs[name]
    assert code == 0, f"ei-run {' '.join(RUNS[name])} failed ({code}):\n{err[-3000:]}"
    lines = (cwd / "results.jsonl").read_text().splitlines()
    assert len(lines) == 1
    return json.loads(lines[0])


def check_learning(rec, learner, labels=None):
    learning = rec["learning"]
    assert learning["learner"] == learner and learning["reward"] == "ei"
    if labels is not None:
        assert learning["actions"] == labels
    table = learning["per_action_window"]
    assert table, "no per-action entries in the window"
    assert set(table) <= set(learning["actions"])
    chosen = sum(e["chosen"] for e in table.values())
    # Each robot's last conflict is never rewarded, so at most 20 window conflicts have no entry.
    conflicts = sum(rec["conflicts_window"].values())
    assert conflicts - rec["robots"] <= chosen <= conflicts
    assert all(0.0 <= e["mean_cost"] <= 1.0 and e["chosen"] > 0 for e in table.values())
    weighted = sum(e["chosen"] * e["mean_cost"] for e in table.values()) / chosen
    assert learning["mean_cost_window"] == pytest.approx(weighted, abs=1e-9)
    assert sum(learning["final_greedy"].values()) == rec["robots"]
    return table


def test_stateless_q_over_the_paper_base_set(runs):
    rec = record(runs, "stateless_paper_base")
    assert rec["method"] == "stateless_q(paper_base)"
    labels = ["original", "best_evade(20ms)", "repel(20ms)", "noise(20ms)", "aggression(20ms)"]
    table = check_learning(rec, "stateless_q", labels)
    assert set(table) == set(labels), "with exploration every action is tried in the window"


def test_hierarchical_q_over_the_paper_sweep(runs):
    rec = record(runs, "hierarchical_paper_sweep")
    assert rec["method"] == "hierarchical_q(paper_sweep)"
    table = check_learning(rec, "hierarchical_q")
    assert len(rec["learning"]["actions"]) == 64
    classes = ("repel", "noise", "aggression", "best_evade")
    assert {label.split("(")[0] for label in table} == set(classes)
    final = rec["learning"]["final_parameter"]
    assert sorted(final) == sorted(classes)
    assert all(final[c].startswith(c + "(") for c in classes)


def test_multistate_q_over_absolute_directions_with_position(runs):
    rec = record(runs, "multistate_absolute_position")
    assert rec["method"] == "multistate_q(absolute)[position]"
    labels = ["north(500ms)", "east(500ms)", "south(500ms)", "west(500ms)"]
    table = check_learning(rec, "multistate_q", labels)
    assert set(table) == set(labels)


def test_single_method_reports_its_own_ei(runs):
    rec = record(runs, "repel_200")
    assert rec["method"] == "repel(200ms)"
    table = check_learning(rec, "fixed", ["repel(200ms)"])
    assert list(table) == ["repel(200ms)"]
    assert rec["python_decisions"] == 0, "a fixed reflex method never calls Python"


@pytest.mark.parametrize(
    ("name", "message"),
    [
        ("fixed_index_too_large", "learner.action=7 is invalid: the action set has 1 action"),
        ("duplicate_actions", "actions.methods[1] repeats actions.methods[0]"),
    ],
)
def test_config_mistakes_are_reported_not_crashed(runs, name, message):
    cwd, code, _, err = runs[name]
    assert code == 2, err[-2000:]
    assert "ei-run: configuration error:" in err and message in err
    assert "Traceback" not in err
    assert not (cwd / "results.jsonl").exists()
