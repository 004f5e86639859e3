"""The optional cluster launchers end to end, on this machine: Ray (in-process, 127.0.0.1) and submitit.

Each runs a two-job Figure 2 sweep, checks both jobs' results, and reruns it to check that finished jobs
are resumed as already done, not simulated again. Skipped when the launcher's extra is not installed
(CI installs only '.[test]'): pip install -e '.[ray]' or '.[cluster]'.
"""

from __future__ import annotations

import importlib.util
from pathlib import Path

import pytest

from ei_framework.results_file import read_jsonl
from tests.experiments.expkit import console, run

pytestmark = pytest.mark.launcher

TWO_JOBS = [
    "+experiment=fig2",
    "line=original,repel_20",
    "robots=10",
    "replications=1",
    "duration=20",
    "window=10",
]


def _require(*modules: str, extra: str) -> None:
    """Skip unless every module is importable (found, not imported: importing ray is slow and noisy)."""
    for module in modules:
        if importlib.util.find_spec(module) is None:
            pytest.skip(f"{module} is not installed: pip install -e '.[{extra}]'")


def _results(sweep: Path) -> dict[Path, list[dict]]:
    return {p: read_jsonl(p) for p in sorted(sweep.rglob("results.jsonl"))}


def _check_both_jobs(sweep: Path) -> dict[Path, int]:
    records = _results(sweep)
    assert {(r["method"], r["robots"], r["seed"]) for rs in records.values() for r in rs} == {
        ("original", 10, 0),
        ("repel(20ms)", 10, 0),
    }
    assert all(len(rs) == 1 and rs[0]["sim_seconds"] == pytest.approx(20) for rs in records.values())
    return {p: p.stat().st_mtime_ns for p in records}


def test_ray_local_runs_a_sweep_and_resumes_it(tmp_path):
    _require("ray", "hydra_plugins.hydra_ray_launcher", extra="ray")
    command = [
        *console("ei-run"),
        *TWO_JOBS,
        "hydra/launcher=ray_local",
        f"hydra.sweep.dir={tmp_path / 'sweep'}",
    ]
    first = run(command, cwd=tmp_path, timeout=300)
    assert "sweep: all 2 jobs finished without error" in first.stdout
    stamps = _check_both_jobs(tmp_path / "sweep")
    again = run(command, cwd=tmp_path, timeout=300)
    # The jobs' prints come back through Ray's log streaming (log_to_driver).
    assert again.stdout.count("ei-run: already done: 1 replications") == 2
    assert {p: p.stat().st_mtime_ns for p in _results(tmp_path / "sweep")} == stamps  # never rewritten


def test_submitit_local_runs_a_sweep_and_resumes_it(tmp_path):
    _require("submitit", "hydra_plugins.hydra_submitit_launcher", extra="cluster")
    sweep = tmp_path / "sweep"
    command = [
        *console("ei-run"),
        *TWO_JOBS,
        "hydra/launcher=submitit_local",
        "hydra.launcher.timeout_min=5",
        f"hydra.sweep.dir={sweep}",
    ]
    run(command, cwd=tmp_path, timeout=300)
    stamps = _check_both_jobs(sweep)
    # Each job's output goes to its own log under the submitit folder, not to the terminal.
    logs_before = set(sweep.glob(".submitit/*/*_log.out"))
    assert len(logs_before) == 2
    run(command, cwd=tmp_path, timeout=300)
    new_logs = set(sweep.glob(".submitit/*/*_log.out")) - logs_before
    assert len(new_logs) == 2
    for log in new_logs:
        assert "ei-run: already done: 1 replications" in log.read_text(encoding="utf-8")
    assert {p: p.stat().st_mtime_ns for p in _results(sweep)} == stamps


def test_the_example_slurm_config_composes_onto_submitit_slurm():
    _require("submitit", "hydra_plugins.hydra_submitit_launcher", extra="cluster")
    from hydra import compose, initialize_config_dir

    from ei_framework.cli.conf_dir import conf_dir

    with initialize_config_dir(config_dir=str(conf_dir()), version_base="1.3"):
        cfg = compose(
            "config", overrides=["+experiment=fig2", "hydra/launcher=slurm_cluster"], return_hydra_config=True
        )
    launcher = cfg.hydra.launcher
    assert launcher._target_.endswith("SlurmLauncher")
    assert (launcher.cpus_per_task, launcher.array_parallelism) == (4, 64)
    assert str(launcher.submitit_folder).endswith(".submitit/%j")
