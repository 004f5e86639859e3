"""A tiny paper sweep end to end: joblib launcher, ei-report's table and figure, resume, failed jobs."""

from __future__ import annotations

import csv
import json
import os
import statistics
import subprocess
from pathlib import Path

import pytest

from ei_framework.report.table import load_rows, markdown_table
from ei_framework.results_file import read_jsonl, write_jsonl_atomically
from tests.experiments.expkit import console, run

pytest.importorskip("hydra_plugins.hydra_joblib_launcher", reason="pip install hydra-joblib-launcher")

# Figure 5's stateless line and Figure 2's original: 2 lines x 2 robot counts x 2 seeds, 20 s each.
TINY = [
    "+experiment=fig2",
    "line=original,stateless_q_paper_base",
    "robots=10,30",
    "replications=2",
    "duration=20",
    "window=10",
    "hydra/launcher=joblib",
    "hydra.launcher.n_jobs=2",
]


def _sweep(tmp: Path, *more: str) -> str:
    return run([*console("ei-run"), *TINY, f"hydra.sweep.dir={tmp / 'sweep'}", *more], cwd=tmp).stdout


@pytest.fixture(scope="module")
def swept(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("tiny")
    out = _sweep(tmp)
    return tmp, out


def _records(sweep: Path) -> dict[Path, list[dict]]:
    return {p: read_jsonl(p) for p in sorted(sweep.rglob("results.jsonl"))}


def test_the_sweep_runs_every_line_and_robot_count(swept):
    tmp, out = swept
    records = _records(tmp / "sweep")
    assert len(records) == 4
    points = {(r["method"], r["robots"], r["seed"]) for rs in records.values() for r in rs}
    assert points == {
        (m, n, s) for m in ("original", "stateless_q(paper_base)") for n in (10, 30) for s in (0, 1)
    }
    assert "sweep: 4/4 jobs done" in out


def test_report_writes_one_csv_row_per_run_a_figure_and_the_means(swept):
    tmp, _ = swept
    sweep = tmp / "sweep"
    run([*console("ei-report"), str(sweep)], cwd=tmp)
    records = [r for rs in _records(sweep).values() for r in rs]
    with (sweep / "results.csv").open(encoding="utf-8") as source:
        rows = list(csv.DictReader(source))
    assert len(rows) == len(records) == 8
    for column in ("robots", "learner.name", "actions.name", "method.name", "world.gothru", "seed"):
        assert column in rows[0]
    keys = ("method", "robots", "seed", "letters_placed_window")
    from_csv = sorted((r["method"], *(int(r[k]) for k in keys[1:])) for r in rows)
    assert from_csv == sorted(tuple(r[k] for k in keys) for r in records)
    assert (sweep / "figure.png").stat().st_size > 10_000
    # The markdown cell of each line and robot count is the mean ± sd of exactly its records.
    table = markdown_table(load_rows(sweep))
    for method in ("original", "stateless_q(paper_base)"):
        for robots in (10, 30):
            values = [
                r["letters_placed_window"] for r in records if (r["method"], r["robots"]) == (method, robots)
            ]
            cell = f"{statistics.fmean(values):.1f} ± {statistics.stdev(values):.1f} (2)"
            line = next(t for t in table.splitlines() if t.startswith(f"| {method} |"))
            assert cell in line


def _drop_last_seed(sweep: Path) -> tuple[dict[Path, list[dict]], dict[Path, int], Path]:
    """Drop one finished seed from one job, as an interrupted sweep would leave it."""
    before = _records(sweep)
    stamps = {p: p.stat().st_mtime_ns for p in before}
    partial = next(iter(before))
    write_jsonl_atomically(partial, before[partial][:1])
    os.utime(partial, ns=(stamps[partial], stamps[partial]))
    return before, stamps, partial


def _untouched_but(partial: Path, before: dict, stamps: dict, after: dict) -> None:
    for path, records in before.items():
        assert [r["seed"] for r in after[path]] == [0, 1]
        if path != partial:
            assert path.stat().st_mtime_ns == stamps[path]  # never rewritten
            assert after[path] == records


def test_a_rerun_skips_finished_jobs_and_reads_a_lost_seed_from_the_run_cache(swept):
    tmp, _ = swept
    sweep = tmp / "sweep"
    before, stamps, partial = _drop_last_seed(sweep)
    out = _sweep(tmp)
    assert out.count("ei-run: already done") == 4
    assert out.count("ei-run: 1 replications read from the run cache") == 1
    after = _records(sweep)
    _untouched_but(partial, before, stamps, after)
    assert after[partial] == before[partial]  # the filed record itself, its wall time included


def test_a_rerun_without_the_run_cache_simulates_only_the_missing_seeds(swept):
    tmp, _ = swept
    sweep = tmp / "sweep"
    before, stamps, partial = _drop_last_seed(sweep)
    out = _sweep(tmp, "run_cache=null")
    assert out.count("ei-run: already done") == 3
    assert out.count("ei-run: resuming: 1 replications done, running 1 more") == 1
    after = _records(sweep)
    _untouched_but(partial, before, stamps, after)
    # Same seed, same config: the re-simulated replication equals the lost one except its wall time and
    # the run_cache key, which does not change a result.
    strip = lambda r: {k: v for k, v in r.items() if k not in ("wall_seconds", "config")}  # noqa: E731
    assert strip(after[partial][1]) == strip(before[partial][1])
    assert after[partial][1]["config"] == {**before[partial][1]["config"], "run_cache": None}


def test_a_failing_job_leaves_error_json_and_the_others_finish(tmp_path):
    # 100000 robots cannot fit on the map: that job's config is refused; the 10-robot job still runs.
    command = [
        *console("ei-run"),
        "+experiment=fig8",
        "line=gothru_original",
        "robots=10,100000",
        "replications=1",
        "duration=5",
        "window=5",
        f"hydra.sweep.dir={tmp_path / 'sweep'}",
    ]
    done = subprocess.run(command, cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert done.returncode == 1, done.stderr  # the sweep ran every job, then reports the failure
    errors = list((tmp_path / "sweep").rglob("error.json"))
    assert len(errors) == 1
    error = json.loads(errors[0].read_text())
    assert error["config"]["robots"] == 100000 and "robots=100000" in error["overrides"]
    assert "ConfigError" in error["error"] and "Traceback" in error["traceback"]
    assert len(list((tmp_path / "sweep").rglob("results.jsonl"))) == 1
    assert "sweep: 1 of 2 job(s) FAILED" in done.stdout
