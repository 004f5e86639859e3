"""Results files lose nothing (issue 13 findings 2, 3, 4 and 12's ``[1,2,3]``; issue 14 item 7's file mode).

The job runs in process (``run_job``) with tiny durations; ``run_one`` is replaced where a test must show
that nothing was simulated. The concurrency cases use real processes.
"""

from __future__ import annotations

import json
import logging
import multiprocessing
import os
import stat
import subprocess
import sys
from pathlib import Path

import pytest
from hydra import compose, initialize_config_dir
from omegaconf import OmegaConf

from ei_framework.api import ConfigError
from ei_framework.cli import run as run_module
from ei_framework.cli.conf_dir import conf_dir
from ei_framework.cli.resume import add_record, finished_records
from ei_framework.results_file import read_jsonl
from tests.experiments.expkit import console

TINY = ["robots=4", "duration=2", "window=1"]


@pytest.fixture(autouse=True)
def _info_logged(caplog):
    caplog.set_level(logging.INFO, logger="ei_framework.run")


def job_config(*overrides: str) -> dict:
    with initialize_config_dir(version_base="1.3", config_dir=str(conf_dir()), job_name="results_tests"):
        cfg = compose(config_name="config", overrides=[*TINY, *overrides])
    plain = OmegaConf.to_container(cfg, resolve=True)
    plain.pop("hydra", None)
    return plain


def run_in(folder: Path, cfg: dict) -> list[dict]:
    """``run_job`` in ``folder``, as Hydra runs a job in its output folder."""
    folder.mkdir(parents=True, exist_ok=True)
    before = os.getcwd()
    os.chdir(folder)
    try:
        return run_module.run_job(cfg)
    finally:
        os.chdir(before)


def forbid_simulation(monkeypatch):
    def refuse(spec):
        raise AssertionError(f"seed {spec.seed} was simulated")

    monkeypatch.setattr(run_module, "run_one", refuse)


def test_a_torn_file_keeps_its_good_record_and_is_set_aside(tmp_path, monkeypatch, caplog):
    cfg = job_config("replications=1")
    (record,) = run_in(tmp_path, cfg)
    path = tmp_path / "results.jsonl"
    torn = path.read_text() + '{"seed": 1, "conf'  # a good record and half a line
    path.write_text(torn)
    forbid_simulation(monkeypatch)
    assert run_in(tmp_path, cfg) == [record]  # seed 0 is not simulated again
    assert read_jsonl(path) == [record]
    aside = tmp_path / "results.jsonl.corrupt"
    assert aside.read_text() == torn  # the whole file, byte for byte
    assert str(aside) in caplog.text


@pytest.mark.parametrize("content", ["[1, 2, 3]\n", "garbage, not JSON\n", '{"seed": "zero"}\n'])
def test_a_file_of_no_records_is_set_aside_not_overwritten(tmp_path, content, caplog):
    path = tmp_path / "results.jsonl"
    path.write_text(content)
    (tmp_path / "results.jsonl.corrupt").write_text("an earlier one")  # never replaced either
    records = run_in(tmp_path, job_config())
    assert read_jsonl(path) == records and len(records) == 1
    assert (tmp_path / "results.jsonl.corrupt").read_text() == "an earlier one"
    assert (tmp_path / "results.jsonl.corrupt.1").read_text() == content
    assert "results.jsonl.corrupt.1" in caplog.text


@pytest.mark.parametrize(
    "value",
    ["", "   ", "/tmp/x/victim.txt", "victim.txt", "../outside.jsonl", "/proc/self/x.jsonl", "sub/"],
)
def test_a_results_file_outside_the_job_folder_or_not_jsonl_is_refused_before_simulating(
    tmp_path, monkeypatch, value
):
    forbid_simulation(monkeypatch)
    with pytest.raises(ConfigError, match="results_file"):
        run_in(tmp_path / "job", job_config(f"results_file='{value}'"))


def test_an_existing_file_elsewhere_is_left_alone(tmp_path, monkeypatch):
    victim = tmp_path / "victim.txt"
    victim.write_text("precious\n")
    forbid_simulation(monkeypatch)
    with pytest.raises(ConfigError, match="results_file"):
        run_in(tmp_path / "job", job_config(f"results_file={victim}"))
    assert victim.read_text() == "precious\n"


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes into read-only folders")
def test_an_unwritable_folder_is_refused_before_simulating(tmp_path, monkeypatch):
    locked = tmp_path / "job" / "ro"
    locked.mkdir(parents=True)
    locked.chmod(0o500)
    forbid_simulation(monkeypatch)
    try:
        with pytest.raises(ConfigError, match="results_file"):
            run_in(tmp_path / "job", job_config("results_file=ro/results.jsonl"))
    finally:
        locked.chmod(0o700)


def test_a_folder_that_cannot_be_made_is_refused_before_simulating(tmp_path, monkeypatch):
    (tmp_path / "job").mkdir()
    (tmp_path / "job" / "taken").write_text("a file where the folder would go")
    forbid_simulation(monkeypatch)
    with pytest.raises(ConfigError, match=r"results_file='taken/results\.jsonl' cannot be written"):
        run_in(tmp_path / "job", job_config("results_file=taken/results.jsonl"))


def test_a_results_file_in_a_subfolder_of_the_job_is_fine(tmp_path):
    run_in(tmp_path, job_config("results_file=out/seeds.jsonl"))
    assert len(read_jsonl(tmp_path / "out" / "seeds.jsonl")) == 1


def test_results_files_get_the_umask_permissions(tmp_path):
    old = os.umask(0o022)
    try:
        run_in(tmp_path, job_config())
    finally:
        os.umask(old)
    assert stat.S_IMODE((tmp_path / "results.jsonl").stat().st_mode) == 0o644


def _add_many(path: str, robots: int, seeds: list[int]) -> None:
    for seed in seeds:
        add_record(Path(path), {"seed": seed, "config": {"robots": robots}, "letters_placed_window": seed})


def test_concurrent_writers_keep_every_record(tmp_path):
    path = tmp_path / "results.jsonl"
    context = multiprocessing.get_context("spawn")
    writers = [context.Process(target=_add_many, args=(str(path), r, list(range(25)))) for r in (10, 20, 30)]
    for w in writers:
        w.start()
    for w in writers:
        w.join(60)
        assert w.exitcode == 0
    records = read_jsonl(path)
    assert sorted((r["config"]["robots"], r["seed"]) for r in records) == [
        (robots, seed) for robots in (10, 20, 30) for seed in range(25)
    ]
    # Each job finds exactly its own records among the others'.
    mine = finished_records(path, {"robots": 20, "replications": 3}, [0, 1, 2])
    assert [(r["config"]["robots"], r["seed"]) for r in mine] == [(20, 0), (20, 1), (20, 2)]


def test_the_same_record_twice_is_kept_once(tmp_path):
    path = tmp_path / "results.jsonl"
    record = {"seed": 0, "config": {"robots": 10, "jobs": 1}}
    add_record(path, record)
    add_record(path, dict(record, config={"robots": 10, "jobs": 2}))  # jobs does not change a record
    assert len(read_jsonl(path)) == 1


def test_two_ei_runs_into_one_folder_lose_nothing(tmp_path):
    """Finding 3's command: both runs exit 0 and all six records are in the folder's results file."""
    folder = tmp_path / "D"
    common = ["replications=3", "duration=30", "window=15", f"hydra.run.dir={folder}"]
    runs = [
        subprocess.Popen([*console("ei-run"), f"robots={n}", *common], cwd=tmp_path, text=True,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        for n in (10, 20)
    ]  # fmt: skip
    for process in runs:
        _, err = process.communicate(timeout=180)
        assert process.returncode == 0, err[-2000:]
    records = read_jsonl(folder / "results.jsonl")
    assert sorted((r["robots"], r["seed"]) for r in records) == [(n, s) for n in (10, 20) for s in range(3)]
    assert not list(folder.glob("results.jsonl.*"))  # nothing had to be set aside


def test_the_report_names_a_file_with_bad_lines_and_reports_the_rest(tmp_path, capsys):
    from ei_framework.cli.report import main as report

    good = tmp_path / "a"
    run_in(good, job_config())
    bad = tmp_path / "b" / "results.jsonl"
    bad.parent.mkdir()
    bad.write_text('[1, 2, 3]\n{"seed": 0, "config": {}}\n{"torn": \n')
    assert report([str(tmp_path), "--no-figure"]) == 0
    captured = capsys.readouterr()
    assert f"{bad}: 3 line(s) are not complete results records" in captured.err
    assert "1 runs" in captured.out
    assert json.loads((good / "results.jsonl").read_text())["robots"] == 4


def test_run_job_reads_as_before_when_nothing_is_wrong(tmp_path, caplog):
    cfg = job_config("replications=2")
    first = run_in(tmp_path, cfg)
    assert [r["seed"] for r in first] == [0, 1]
    again = run_in(tmp_path, cfg)
    assert again == first
    assert "already done: 2 replications" in caplog.text
    assert sys.modules["ei_framework.cli.run"] is run_module
