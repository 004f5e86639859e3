"""Tuning a method's duration with Optuna: three tiny trials, a reproducible best duration within the range.

Skipped without the optuna extra (pip install -e '.[optuna]'); CI installs only '.[test]'.
"""

from __future__ import annotations

import importlib.util
import statistics

import pytest
import yaml

from ei_framework.results_file import read_jsonl
from tests.experiments.expkit import console, run

pytestmark = pytest.mark.launcher

if importlib.util.find_spec("hydra_plugins.hydra_optuna_sweeper") is None:
    pytest.skip("hydra-optuna-sweeper is not installed: pip install -e '.[optuna]'", allow_module_level=True)

TINY = [
    "+experiment=tune_duration",
    "robots=10",
    "replications=2",
    "duration=20",
    "window=10",
    "hydra.sweeper.n_trials=3",
]


def _tune(tmp_path, name):
    sweep = tmp_path / name
    run([*console("ei-run"), *TINY, f"hydra.sweep.dir={sweep}"], cwd=tmp_path, timeout=300)
    return sweep, yaml.safe_load((sweep / "optimization_results.yaml").read_text(encoding="utf-8"))


def test_three_trials_name_a_best_duration_in_range_and_its_mean_letters(tmp_path):
    sweep, result = _tune(tmp_path, "a")
    best = result["best_params"]["method.duration_ms"]
    assert isinstance(best, int) and 20 <= best <= 2000
    # Optuna maximised what the job returned: the mean letters placed in the window over the seeds.
    trials = {}
    for path in sweep.rglob("results.jsonl"):
        records = read_jsonl(path)
        duration_ms = records[0]["config"]["method"]["duration_ms"]
        assert [r["seed"] for r in records] == [0, 1]
        assert {r["method"] for r in records} == {f"repel({duration_ms}ms)"}
        trials[duration_ms] = statistics.fmean(r["letters_placed_window"] for r in records)
    assert 1 <= len(trials) <= 3 and best in trials
    assert result["best_value"] == pytest.approx(max(trials.values()))
    assert trials[best] == pytest.approx(result["best_value"])
    # The sampler is seeded: the same settings give the same study.
    _, again = _tune(tmp_path, "b")
    assert again == result
