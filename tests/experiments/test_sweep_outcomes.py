"""What a researcher sees of a sweep: progress, the failed jobs, the exit status, run.log, line overrides."""

from __future__ import annotations

import json
import re
import subprocess
from pathlib import Path

from ei_framework.results_file import read_jsonl
from tests.experiments.expkit import console

SHORT = ["duration=5", "window=5"]


def _ei_run(tmp: Path, *arguments: str) -> subprocess.CompletedProcess[str]:
    command = [*console("ei-run"), *arguments]
    return subprocess.run(command, cwd=tmp, capture_output=True, text=True, timeout=300)


def test_a_plain_sweep_with_a_failed_job_prints_progress_lists_it_and_exits_1(tmp_path):
    # 100000 robots cannot fit on the map: that job is refused; the 5-robot job still runs.
    sweep = tmp_path / "sweep"
    done = _ei_run(tmp_path, "-m", "robots=5,100000", *SHORT, f"hydra.sweep.dir={sweep}")
    assert done.returncode == 1, done.stderr
    assert "sweep: 2 jobs into" in done.stdout
    assert "sweep: 1/2 jobs done" in done.stdout
    assert "sweep: 2/2 jobs done, 1 FAILED" in done.stdout
    assert "sweep: 1 of 2 job(s) FAILED:" in done.stdout
    failed_line = next(line for line in done.stdout.splitlines() if "ConfigError" in line)
    failed_dir = Path(failed_line.split(":")[0].strip())
    assert json.loads((failed_dir / "error.json").read_text())["config"]["robots"] == 100000
    assert len(list(sweep.rglob("results.jsonl"))) == 1


def test_a_sweep_without_failures_exits_0_even_beside_an_old_failure(tmp_path):
    # An error.json of a job that is not part of this sweep (an earlier sweep into the same folder).
    sweep = tmp_path / "sweep"
    (sweep / "old").mkdir(parents=True)
    (sweep / "old" / "error.json").write_text(json.dumps({"error": "ConfigError: old"}))
    done = _ei_run(tmp_path, "-m", "robots=3,4", *SHORT, f"hydra.sweep.dir={sweep}")
    assert done.returncode == 0, done.stderr
    assert "sweep: 2/2 jobs done [" in done.stdout
    assert "sweep: all 2 jobs finished without error" in done.stdout


def test_the_same_mistake_exits_2_in_a_single_run(tmp_path):
    done = _ei_run(tmp_path, "robots=100000", *SHORT, f"hydra.run.dir={tmp_path / 'job'}")
    assert done.returncode == 2
    assert "robots=100000 is impossible" in done.stderr


def test_replications_report_progress_and_run_log_holds_the_summary(tmp_path):
    job = tmp_path / "job"
    done = _ei_run(tmp_path, "replications=3", "robots=4", *SHORT, f"hydra.run.dir={job}")
    assert done.returncode == 0, done.stderr
    progress = [line for line in done.stderr.splitlines() if line.startswith("replications:")]
    counts = [re.search(r"(\d+)/3", line).group(1) for line in progress]
    assert counts == ["0", "1", "2", "3"]  # one line per state, no carriage-return smear
    log = (job / "run.log").read_text()
    assert "ei-run: 4 robots, method original" in log and "seeds 0..2" in log
    assert f"results: {job / 'results.jsonl'}" in log
    assert "ei-run: 4 robots" in done.stdout  # the console shows the same summary


def test_a_line_sweep_takes_a_method_parameter_from_the_command_line(tmp_path):
    sweep = tmp_path / "sweep"
    done = _ei_run(
        tmp_path,
        "+experiment=fig2",
        "line=repel_20,noise_20",
        "method.duration_ms=50",
        "robots=4",
        "replications=1",
        *SHORT,
        f"hydra.sweep.dir={sweep}",
    )
    assert done.returncode == 0, done.stderr
    records = [r for path in sorted(sweep.rglob("results.jsonl")) for r in read_jsonl(path)]
    assert sorted(r["method"] for r in records) == ["noise(50ms)", "repel(50ms)"]
    assert {r["config"]["method"]["duration_ms"] for r in records} == {50}
    folders = sorted(p.parent.name for p in sweep.rglob("results.jsonl"))
    assert folders == [
        f"duration=5,line={line},method.duration_ms=50,robots=4,window=5" for line in ("noise_20", "repel_20")
    ]
    # The line's other settings stay: noise keeps its spread.
    noise = next(r for r in records if r["method"].startswith("noise"))
    assert noise["config"]["method"]["spread_deg"] == 45


def test_a_command_line_parameter_replaces_the_experiments_sweep_of_it(tmp_path):
    # auc sweeps method.duration_ms over six values; given on the command line, only that value runs.
    sweep = tmp_path / "sweep"
    done = _ei_run(
        tmp_path,
        "+experiment=auc",
        "method=repel",
        "method.duration_ms=200",
        "robots=4",
        "replications=1",
        *SHORT,
        f"hydra.sweep.dir={sweep}",
    )
    assert done.returncode == 0, done.stderr
    assert "sweep: 1 jobs into" in done.stdout
    (folder,) = [p.parent.name for p in sweep.rglob("results.jsonl")]
    assert folder == "duration=5,method.duration_ms=200,method=repel,robots=4,window=5"


def test_a_parameter_the_chosen_method_lacks_is_refused_by_name(tmp_path):
    done = _ei_run(tmp_path, "method.duration_ms=50", *SHORT, f"hydra.run.dir={tmp_path / 'job'}")
    assert done.returncode == 2
    assert "method.duration_ms: unknown parameter of method 'original'; allowed:" in done.stderr


def test_help_describes_the_apps_own_keys(tmp_path):
    from ei_framework.cli.run_config import TOP_LEVEL_KEYS

    done = _ei_run(tmp_path, "--help")
    assert done.returncode == 0
    assert done.stdout.startswith("ei-run: simulate the Alphabet Soup warehouse")
    groups = ("world", "motion", "allocator", "method", "learner", "actions", "reward")
    for key in sorted(TOP_LEVEL_KEYS - set(groups)):
        assert re.search(rf"^\s+{key}=", done.stdout, re.M) or f" {key}=" in done.stdout, key
    for group in groups:
        assert re.search(rf"^{group}: ", done.stdout, re.M), group
    assert "Exit status" in done.stdout and "Powered by Hydra" not in done.stdout
