"""ei-report never averages runs of different settings; --metric, --x, --error, captions and ticks."""

from __future__ import annotations

import csv
import math
import statistics

import pytest

from ei_framework.cli.report import main as report
from ei_framework.report.figure import integer_ticks
from ei_framework.results_file import write_jsonl_atomically


def _record(
    robots,
    seed,
    letters,
    duration=120.0,
    window=60.0,
    method="original",
    duration_ms=None,
    robot_hits=0,
    warmup=0.0,
):
    method_config = {"name": method} if duration_ms is None else {"name": method, "duration_ms": duration_ms}
    label = method if duration_ms is None else f"{method}({duration_ms}ms)"
    return {
        "robots": robots,
        "seed": seed,
        "method": label,
        "letters_placed_window": letters,
        "collisions_window": {"robot": robot_hits},
        "learning": {},
        "config": {
            "robots": robots,
            "seed": 0,
            "replications": 2,
            "jobs": 1,
            "duration": duration,
            "window": window,
            "warmup": warmup,
            "method": method_config,
            "world": {"gothru": False},
        },
    }


def _job(root, name, records):
    write_jsonl_atomically(root / name / "results.jsonl", records)


@pytest.fixture
def mixed(tmp_path):
    """Two 120-s jobs at 10 and 20 robots and one 60-s job at 10 robots, all of the same line."""
    _job(tmp_path, "a", [_record(10, 0, 4), _record(10, 1, 6)])
    _job(tmp_path, "b", [_record(20, 0, 10), _record(20, 1, 12)])
    _job(tmp_path, "c", [_record(10, 0, 1, duration=60.0), _record(10, 1, 3, duration=60.0)])
    return tmp_path


def _table_lines(out: str) -> dict[str, str]:
    return {line.split("|")[1].strip(): line for line in out.splitlines() if line.startswith("| ")}


def test_a_mixed_folder_is_split_into_labelled_lines_never_averaged(mixed, capsys):
    assert report([str(mixed)]) == 0
    captured = capsys.readouterr()
    lines = _table_lines(captured.out)
    sd = statistics.stdev([4, 6])  # hand: both pairs differ by 2
    assert f"| 5.0 ± {sd:.1f} (2) | 11.0 ± {sd:.1f} (2) |" in lines["original [duration=120.0]"]
    assert f"| 2.0 ± {sd:.1f} (2) |  |" in lines["original [duration=60.0]"]
    assert "(4)" not in captured.out and "(3)" not in captured.out
    assert "line 'original' holds runs of 2 different settings" in captured.err
    with (mixed / "results.csv").open() as source:
        by_job = {row["job"]: row["line"] for row in csv.DictReader(source)}
    assert by_job == {
        "a": "original [duration=120.0]",
        "b": "original [duration=120.0]",
        "c": "original [duration=60.0]",
    }


def test_a_mixed_folder_is_refused_on_request_naming_the_keys(mixed, capsys):
    assert report([str(mixed), "--mixed", "refuse"]) == 2
    err = capsys.readouterr().err
    assert "line 'original' holds runs of 2 different settings (duration = 120.0, 60.0)" in err
    assert not (mixed / "figure.png").exists()


def test_the_caption_says_duration_window_seeds_and_error_bars(tmp_path, capsys):
    _job(tmp_path, "a", [_record(10, s, s) for s in range(3)])
    _job(tmp_path, "b", [_record(30, s, 2 * s) for s in range(3)])
    assert report([str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert (
        "Mean letters_placed_window per point; error bars: one standard deviation over the seeds. "
        "Runs of 120 s, measured over the last 60 s. 3 seeds per point (seeds 0..2)."
    ) in out
    assert report([str(tmp_path), "--error", "se"]) == 0
    assert "error bars: one standard error of the mean (sd / sqrt(seeds))" in capsys.readouterr().out
    with (tmp_path / "figure.csv").open() as source:
        points = {int(row["robots"]): row for row in csv.DictReader(source)}
    # Seeds 0, 1, 2 at 30 robots placed 0, 2, 4 letters: mean 2, sd 2, se 2 / sqrt(3).
    assert float(points[30]["mean"]) == 2.0 and float(points[30]["sd"]) == 2.0
    assert float(points[30]["se"]) == pytest.approx(2 / math.sqrt(3))
    assert points[30]["duration"] == "120.0" and points[30]["window"] == "60.0"
    assert points[30]["seeds"] == "[0, 1, 2]" and points[30]["method.name"] == "original"
    assert (tmp_path / "figure.png").stat().st_size > 10_000


def test_the_caption_names_a_warm_up(tmp_path, capsys):
    _job(tmp_path, "a", [_record(10, s, s, duration=600.0, window=300.0, warmup=400.0) for s in range(2)])
    assert report([str(tmp_path)]) == 0
    assert "Runs of 600 s after an unmeasured warm-up of 400 s, measured over the last 300 s." in (
        capsys.readouterr().out
    )


def test_metric_and_x_choose_the_axes(tmp_path, capsys):
    for d, hits in ((20, (1, 3)), (200, (5, 9))):
        _job(
            tmp_path,
            f"d{d}",
            [_record(10, s, 0, method="repel", duration_ms=d, robot_hits=h) for s, h in enumerate(hits)],
        )
    assert report([str(tmp_path), "--x", "method.duration_ms", "--metric", "collisions_window.robot"]) == 0
    out = capsys.readouterr().out
    assert "| line \\ method.duration_ms (collisions_window.robot) | 20 | 200 |" in out
    # One line: repel's label differs by duration, so each duration is its own label here.
    assert "| repel(20ms) | 2.0 ± 1.4 (2) |  |" in out and "| repel(200ms) |  | 7.0 ± 2.8 (2) |" in out


def test_an_unknown_metric_or_x_is_refused_with_the_allowed_names(mixed, capsys):
    assert report([str(mixed), "--metric", "letters"]) == 2
    err = capsys.readouterr().err
    assert "--metric letters: not a numeric result of every run; allowed:" in err
    assert "letters_placed_window" in err and "collisions_window.robot" in err
    assert report([str(mixed), "--x", "method.name"]) == 2
    allowed = "allowed: duration, robots, warmup, window"
    assert f"--x method.name: not a numeric setting of every run; {allowed}" in capsys.readouterr().err


def test_robot_ticks_are_the_integer_counts():
    assert integer_ticks([10, 50]) == [10, 50]  # matplotlib alone would tick 10, 15, ..., 50 or 12.5
    assert integer_ticks([10.0, 20.0]) == [10, 20]
    assert integer_ticks([0.5, 1.0]) is None
    assert integer_ticks(list(range(30))) is None  # too many to list: an integer locator instead


def test_auc_refuses_to_average_runs_of_different_settings(tmp_path, capsys):
    def fixed(robots, seed, letters, duration):
        record = _record(robots, seed, letters, duration=duration, method="repel", duration_ms=200)
        record["config"]["learner"] = {"name": "fixed"}
        return record

    _job(tmp_path, "a", [fixed(10, 0, 4, 120.0), fixed(20, 0, 8, 120.0)])
    assert report([str(tmp_path), "--auc"]) == 0
    assert "repel: best parameter 200 ms" in capsys.readouterr().out
    _job(tmp_path, "b", [fixed(10, 1, 1, 60.0)])
    assert report([str(tmp_path), "--auc"]) == 2
    assert (
        "repel at 200 ms holds runs of 2 different settings (differing in duration)"
        in capsys.readouterr().err
    )
