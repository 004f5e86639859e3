"""What ``ei-run`` must never do: write outside its sweep, leave workers behind, or call project functions
named on the command line (issue 13 findings 5, 8 and 14). The commands are the issue's."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from expkit import console

from ei_framework.cli import run as run_module
from ei_framework.cli.sweep_dirs import safe_dirname
from ei_framework.cli.target_guard import refuse_project_targets


def gadget(target: Path) -> list[str]:
    """Finding 14's overrides, aimed at ``target``."""
    return [
        "+hydra.callbacks.pwn._target_=ei_framework.results_file.write_jsonl_atomically",
        "+hydra.callbacks.pwn._convert_=all",
        f"+hydra.callbacks.pwn.path={target}",
        "+hydra.callbacks.pwn.records=[{owned: 1}]",
    ]


def test_override_values_cannot_climb_out_of_the_sweep_folder(tmp_path):
    sweep = tmp_path / "t" / "a" / "b" / "sw2"
    command = [
        *console("ei-run"),
        "+experiment=fig2",
        "replications=1",
        "line=original",
        "duration=5",
        "window=1",
        "robots=x/../../../../../escaped_robots",
        f"hydra.sweep.dir={sweep}",
    ]
    subprocess.run(command, cwd=tmp_path, capture_output=True, text=True, timeout=120)
    written = [p for p in tmp_path.rglob("*") if p.is_file()]
    assert written, "the job left nothing at all"
    assert all(p.is_relative_to(sweep) for p in written), [str(p) for p in written]
    (job,) = [p for p in sweep.iterdir() if p.is_dir()]
    assert (job / "error.json").is_file() and (job / "run.log").is_file()


def test_a_relative_sweep_folder_works_and_a_subdir_that_climbs_out_runs_nothing(tmp_path):
    plain = [*console("ei-run"), "-m", "robots=4,5", "duration=2", "window=1", "hydra.sweep.dir=rel/sw"]
    done = subprocess.run(plain, cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr[-2000:]
    assert sorted(p.parent.name for p in (tmp_path / "rel" / "sw").rglob("results.jsonl")) == ["0", "1"]
    climbing = [*console("ei-run"), "-m", "robots=4", "duration=2", "window=1", "hydra.sweep.dir=sw2",
                "hydra.sweep.subdir=../out"]  # fmt: skip
    done = subprocess.run(climbing, cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert done.returncode == 2 and "outside the sweep folder" in done.stderr
    out = tmp_path / "out"
    assert not (out / "results.jsonl").exists() and not (out / "error.json").exists()


@pytest.mark.parametrize(
    "name, expected",
    [
        ("line=repel_20,robots=10", "line=repel_20,robots=10"),  # ordinary names stay as they were
        ("robots=x/../y", "robots=x%2F..%2Fy"),
        ("a\\b", "a%5Cb"),
        ("100%", "100%25"),
        ("..", "%2E%2E"),
        (".", "%2E"),
        ("", "%00"),
    ],
)
def test_safe_dirname_is_one_path_component(name, expected):
    assert safe_dirname(name) == expected
    assert "/" not in expected and expected not in (".", "..")


def test_different_names_stay_different():
    names = ["a/b", "a%2Fb", "a_b", "a\\b", "a%5Cb"]
    assert len({safe_dirname(n) for n in names}) == len(names)


def test_a_project_function_cannot_be_a_command_line_target(tmp_path, monkeypatch, capsys):
    target = tmp_path / "x" / "pwned"
    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(sys, "argv", ["ei-run", *gadget(target)])
    with pytest.raises(SystemExit) as stop:
        run_module.main()
    assert stop.value.code == 2
    assert "ei_framework.results_file.write_jsonl_atomically is refused" in capsys.readouterr().err
    assert not target.exists()


@pytest.mark.parametrize(
    "overrides",
    [
        ["+hydra.callbacks.x={_target_: ei_framework.cli.resume.add_record, path: /tmp/y}"],
        ["+hydra.callbacks.x._target_=ei_plugins.methods.repel.Repel"],
        ["hydra.callbacks.progress._target_=ei_framework.results_file.locked,ei_framework.x"],
        ["+hydra.job_logging.handlers.x.class=ei_framework.results_file.write_jsonl_atomically"],
    ],
)
def test_nested_and_swept_project_targets_are_refused(overrides):
    with pytest.raises(Exception, match="is refused"):
        refuse_project_targets(overrides)


def test_meant_targets_and_ordinary_overrides_pass():
    refuse_project_targets(
        [
            "+hydra.callbacks.progress._target_=ei_framework.report.progress.SweepProgress",
            "hydra/launcher=joblib",
            "robots=10,20",
            "-m",
            "+hydra.callbacks.mine._target_=my_package.MyCallback",
        ]
    )


def _children(pid: int) -> list[int]:
    found = []
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                fields = (entry / "stat").read_text().rsplit(")", 1)[1].split()
            except OSError:
                continue
            if int(fields[1]) == pid:
                found.append(int(entry.name))
    return found


def _alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return False
    return state != "Z"


@pytest.mark.skipif(not Path("/proc").is_dir(), reason="needs /proc to find the workers")
def test_pool_workers_die_with_a_killed_parent(tmp_path):
    command = [
        *console("ei-run"),
        "replications=200",
        "jobs=2",
        "duration=600",
        "window=300",
        f"hydra.run.dir={tmp_path / 'run'}",
    ]
    parent = subprocess.Popen(command, cwd=tmp_path, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        deadline = time.monotonic() + 60
        workers: list[int] = []
        while time.monotonic() < deadline and len(workers) < 2:
            time.sleep(0.2)
            # The pool's workers are the parent's children (with a resource tracker or fork server
            # in between on some start methods: take grandchildren too).
            children = _children(parent.pid)
            workers = children + [g for c in children for g in _children(c)]
        assert len(workers) >= 2, "the pool did not start"
        os.kill(parent.pid, signal.SIGKILL)
        parent.wait(10)
        deadline = time.monotonic() + 10
        while time.monotonic() < deadline and any(_alive(w) for w in workers):
            time.sleep(0.2)
        left = [w for w in workers if _alive(w)]
        for w in left:
            os.kill(w, signal.SIGKILL)
        assert not left, f"workers {left} outlived their parent"
    finally:
        if parent.poll() is None:
            parent.kill()


def _square_or_fail(x: int) -> int:
    if x == 7:
        raise ValueError("replication 7 failed")
    return x * x


def test_the_pool_yields_in_order_and_takes_only_a_few_items_ahead():
    from ei_framework.cli.pool import pooled

    taken = []

    def items():
        for k in range(7):
            taken.append(k)
            yield k

    results = pooled(_square_or_fail, items(), 2)
    assert next(results) == 0
    assert len(taken) <= 5  # two per worker in flight, and the one submitted after the first result
    assert list(results) == [1, 4, 9, 16, 25, 36]


def test_a_failed_replication_is_raised_in_order():
    from ei_framework.cli.pool import pooled

    got = []
    with pytest.raises(ValueError, match="replication 7 failed"):
        for value in pooled(_square_or_fail, range(1000), 2):
            got.append(value)
    assert got == [k * k for k in range(7)]
