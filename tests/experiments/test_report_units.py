"""ei-report's pieces on hand-made records: flattening, area under curve, learned parameters, resume rules."""

from __future__ import annotations

import json

import pytest

from ei_framework.cli.resume import finished_records
from ei_framework.report.auc import areas, format_areas, trapezoid
from ei_framework.report.learned import format_learned, learned_parameters
from ei_framework.report.progress import progress_line
from ei_framework.report.table import flatten, line_label, row_of
from ei_framework.results_file import read_jsonl, write_jsonl_atomically


def _record(
    robots, seed, letters, method="repel", duration_ms=200, learner="fixed", gothru=False, final=None
):
    config = {
        "robots": robots,
        "seed": 0,
        "replications": 2,
        "learner": {"name": learner},
        "method": {"name": method, "duration_ms": duration_ms},
        "world": {"gothru": gothru, "colour_probabilities": [0.5, 0.5]},
    }
    learning = {"final_parameter": final} if final else {}
    label = f"{method}({duration_ms}ms)" if learner == "fixed" else f"{learner}(paper_sweep)"
    return {
        "robots": robots,
        "seed": seed,
        "method": label,
        "letters_placed_window": letters,
        "collisions": {"robot": 1},
        "learning": learning,
        "config": config,
    }


def test_flatten_and_rows():
    assert flatten({"a": {"b": 1, "c": [1, 2]}, "d": "x"}) == {"a.b": 1, "a.c": "[1, 2]", "d": "x"}
    row = row_of(_record(10, 1, 7), "job")
    assert row["seed"] == 1  # the replication's seed, not the job's first seed
    assert row["method.duration_ms"] == 200 and row["collisions.robot"] == 1 and row["job"] == "job"
    assert line_label(_record(10, 0, 1, method="original", gothru=True)) == "original(200ms) GoThru"


def test_trapezoid_and_best_parameter():
    assert trapezoid([10, 20, 40], [1, 3, 3]) == pytest.approx(20 + 60)
    rows = [
        row_of(_record(r, s, letters, duration_ms=d), "j")
        for d, scale in ((200, 1), (500, 2))
        for r in (10, 20)
        for s, letters in ((0, scale * r), (1, scale * r + 2))
    ]
    result = areas(rows)
    assert result["repel"][200][0] == pytest.approx(trapezoid([10, 20], [11, 21]))
    assert result["repel"][500][0] == pytest.approx(trapezoid([10, 20], [21, 41]))
    assert "repel: best parameter 500 ms" in format_areas(rows)


def test_learned_parameters_counts_runs():
    finals = [{"repel": "repel(700ms)"}, {"repel": "repel(700ms)"}, {"repel": "repel(20ms)"}]
    rows = [row_of(_record(10, k, 1, learner="hierarchical_q", final=f), "j") for k, f in enumerate(finals)]
    assert learned_parameters(rows)["repel"].most_common(1) == [("repel(700ms)", 2)]
    assert format_learned(rows).startswith("repel: repel(700ms) (2/3 runs)")


def test_finished_records_are_the_matching_seeds_and_the_others_stay_in_the_file(tmp_path):
    path = tmp_path / "results.jsonl"
    mine = _record(10, 0, 5)
    other = _record(10, 1, 5)
    other["config"] = dict(other["config"], robots=20)  # another config in the same file
    write_jsonl_atomically(path, [mine, other])
    config = dict(mine["config"], replications=5, jobs=2)  # volatile keys do not matter
    assert finished_records(path, config, [0, 1]) == [json.loads(json.dumps(mine))]
    assert read_jsonl(path) == [mine, other]  # another job's records are its own, not set aside


def test_progress_line_counts_and_extrapolates_the_time_left():
    # 3 of 12 jobs in 60 s: the 9 left take 180 s at the same pace.
    assert progress_line(3, 12, 60.0) == "sweep: 3/12 jobs done [01:00 elapsed, about 03:00 left]"
    failed = progress_line(3, 12, 60.0, failed=1)
    assert failed == "sweep: 3/12 jobs done, 1 FAILED [01:00 elapsed, about 03:00 left]"
    assert progress_line(12, 12, 3725.0) == "sweep: 12/12 jobs done [1:02:05 elapsed, about 00:00 left]"


def test_window_choices_sum_choices_and_weight_costs_over_runs():
    from ei_framework.report.learned import window_choices

    rows = []
    for chosen, cost in ((3, 0.5), (1, 0.9)):
        record = _record(10, 0, 1, learner="hierarchical_q", final={"repel": "repel(20ms)"})
        record["learning"]["per_action_window"] = {
            "repel(20ms)": {"chosen": chosen, "mean_cost": cost},
            "repel(700ms)": {"chosen": 0, "mean_cost": None},
        }
        rows.append(row_of(record, "j"))
    n, cost = window_choices(rows)["repel"]["repel(20ms)"]
    assert n == 4 and cost == pytest.approx((3 * 0.5 + 1 * 0.9) / 4)
    assert "repel(700ms)" not in window_choices(rows)["repel"]
    assert "repel: repel(20ms) 4 x, EI 0.600" in format_learned(rows)


def test_parquet_holds_one_row_per_run(tmp_path):
    pq = pytest.importorskip("pyarrow.parquet")
    from ei_framework.report.table import write_parquet

    rows = [row_of(_record(r, s, r + s), "j") for r in (10, 20) for s in (0, 1, 2)]
    rows[0]["mixed"], rows[1]["mixed"] = 1, "x"  # a column of mixed types is written as text
    assert write_parquet(rows, tmp_path / "results.parquet")
    table = pq.read_table(tmp_path / "results.parquet")
    assert table.num_rows == 6
    assert table.column("letters_placed_window").to_pylist() == [r["letters_placed_window"] for r in rows]
    assert table.column("mixed").to_pylist()[:3] == ["1", "x", None]


def test_sweep_size_counts_choices_trials_and_admits_intervals():
    from omegaconf import OmegaConf

    from ei_framework.report.progress import sweep_size

    def config(params, task, **sweeper):
        return OmegaConf.create(
            {"hydra": {"sweeper": {"params": params, **sweeper}, "overrides": {"task": task}}}
        )

    # 3 lines x 2 robot counts; the command line's robots replace the config's 10 robot counts.
    assert (
        sweep_size(config({"robots": "10,20,30,40,50,60,70,80,90,100", "line": "a,b,c"}, ["robots=10,20"]))
        == 6
    )
    assert sweep_size(config({}, ["seed=range(0,4)", "duration=20"])) == 4
    assert (
        sweep_size(config({"method.duration_ms": "tag(log, int(interval(20, 2000)))"}, [], n_trials=12)) == 12
    )
    assert sweep_size(config({"method.duration_ms": "interval(20, 2000)"}, [])) is None


def test_csv_text_a_spreadsheet_would_run_is_escaped_and_numbers_are_not(tmp_path):
    import csv

    from ei_framework.report.table import write_csv

    rows = [
        {"label": '=HYPERLINK("http://x")', "robots": 10, "delta": -1.5, "note": "+cmd", "at": "@SUM(A1)"},
        {"label": "original", "robots": 20, "delta": 2.0, "note": "-x", "at": "\tTAB"},
    ]
    path = tmp_path / "results.csv"
    write_csv(rows, path)
    with path.open(newline="") as source:
        read = list(csv.DictReader(source))
    assert [r["label"] for r in read] == ['\'=HYPERLINK("http://x")', "original"]
    assert [r["note"] for r in read] == ["'+cmd", "'-x"]
    assert [r["at"] for r in read] == ["'@SUM(A1)", "'\tTAB"]
    assert [r["delta"] for r in read] == ["-1.5", "2.0"]  # numbers stay numbers


def test_progress_counts_each_job_once_when_two_sweeps_share_a_folder(tmp_path, capsys):
    from types import SimpleNamespace

    from hydra.types import RunMode

    from ei_framework.report.progress import PROGRESS_FILE, SweepProgress

    sweep = tmp_path / "sweep"
    sweep.mkdir()
    (sweep / PROGRESS_FILE).write_text(json.dumps({"total": 3, "start": 0.0}) + "\n")
    callback = SweepProgress()
    for _sweep_run in range(2):  # two identical sweeps: each runs jobs 0, 1, 2
        for job in range(3):
            config = SimpleNamespace(
                hydra=SimpleNamespace(
                    runtime=SimpleNamespace(cwd=str(tmp_path), output_dir=str(sweep / str(job))),
                    sweep=SimpleNamespace(dir="sweep"),
                    mode=RunMode.MULTIRUN,
                    job=SimpleNamespace(num=job),
                )
            )
            callback.on_job_end(config, None)
    lines = [line for line in capsys.readouterr().out.splitlines() if "jobs done" in line]
    assert [line.split()[1] for line in lines] == ["1/3", "2/3", "3/3", "3/3", "3/3", "3/3"]
