"""``ei_framework.run`` is ``ei-run``'s job from Python: the same records, the same errors."""

from __future__ import annotations

import json
import logging
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from hydra.errors import ConfigCompositionException, MissingConfigException

import ei_framework
from ei_framework.api import ConfigError
from ei_framework.run_api import override_strings

TINY = ["robots=6", "duration=20", "window=10", "learner=stateless_q", "actions=paper_base"]


def ei_run(args: list[str], cwd: Path) -> subprocess.CompletedProcess[str]:
    beside = Path(sys.executable).with_name("ei-run")
    found = str(beside) if beside.exists() else shutil.which("ei-run")
    if found is None:
        pytest.fail("ei-run is not installed beside the interpreter or on PATH")
    return subprocess.run(
        [found, *args, f"hydra.run.dir={cwd / 'job'}"], cwd=cwd, capture_output=True, text=True, timeout=300
    )


def without_wall_time(records):
    """Records as results.jsonl stores them (JSON), less the measured wall time."""
    return json.loads(json.dumps([{k: v for k, v in r.items() if k != "wall_seconds"} for r in records]))


def test_records_equal_ei_runs_for_the_same_overrides(tmp_path):
    overrides = [*TINY, "seed=3", "replications=2", "use_kernel_learner=false"]
    done = ei_run(overrides, tmp_path)
    assert done.returncode == 0, done.stderr
    lines = (tmp_path / "job" / "results.jsonl").read_text(encoding="utf-8").splitlines()
    from_cli = [json.loads(line) for line in lines]
    from_python = ei_framework.run(overrides)
    assert [r["seed"] for r in from_python] == [3, 4]
    assert without_wall_time(from_python) == without_wall_time(from_cli)  # config echo included
    as_mapping = {
        "robots": 6,
        "duration": 20,
        "window": 10,
        "learner": "stateless_q",
        "actions": "paper_base",
        "seed": 3,
        "replications": 2,
        "use_kernel_learner": False,
    }
    assert without_wall_time(ei_framework.run(as_mapping)) == without_wall_time(from_cli)


def test_two_processes_give_the_same_records_as_one():
    one = ei_framework.run([*TINY, "replications=2"])
    two = ei_framework.run([*TINY, "replications=2", "jobs=2"])
    assert without_wall_time(one) == without_wall_time(
        [{**r, "config": o["config"]} for r, o in zip(two, one, strict=True)]
    )
    assert two[0]["config"]["jobs"] == 2


@pytest.mark.parametrize(
    ("overrides", "error"),
    [
        (["robots=0"], ConfigError),
        (["learner=stateless_q", "learner.rho=2"], ConfigError),
        (["state=[position]"], ConfigError),  # with the default learner, which ignores state
        (["nonexistent_key=1"], ConfigCompositionException),
        (["learner=no_such_learner"], MissingConfigException),
    ],
)
def test_errors_are_ei_runs(tmp_path, overrides, error):
    done = ei_run(overrides, tmp_path)
    assert done.returncode != 0
    with pytest.raises(error) as raised:
        ei_framework.run(overrides)
    message = str(raised.value)
    if error is ConfigError:
        assert done.returncode == 2
        assert f"ei-run: configuration error: {message}\n" in done.stderr
    else:
        assert message.splitlines()[0] in done.stderr
    assert not (tmp_path / "job" / "results.jsonl").exists()


def test_output_dir_is_ei_runs_job_directory(tmp_path, caplog):
    first = ei_framework.run([*TINY, "replications=2"], output_dir=tmp_path / "out")
    stored = [json.loads(line) for line in (tmp_path / "out" / "results.jsonl").read_text().splitlines()]
    assert without_wall_time(stored) == without_wall_time(first)
    with caplog.at_level(logging.INFO, logger="ei_framework.run"):
        again = ei_framework.run([*TINY, "replications=2"], output_dir=tmp_path / "out")
    assert again == stored  # resumed: nothing re-run, the stored records returned
    assert "ei-run: already done: 2 replications" in caplog.text
    assert Path.cwd() != tmp_path / "out"


def test_render_needs_an_output_dir(tmp_path):
    with pytest.raises(ConfigError, match="render=png draws files into the job's directory"):
        ei_framework.run([*TINY, "render=png"])
    ei_framework.run([*TINY, "render=png"], output_dir=tmp_path)
    assert (tmp_path / "final.png").stat().st_size > 0


def test_mapping_values_keep_their_python_types():
    assert override_strings(
        {
            "dt": "reference",
            "seed": 3,
            "world.gothru": True,
            "state": ["position", {"name": "heading", "bins": 8}],
        }
    ) == ["dt='reference'", "seed=3", "world.gothru=true", "state=['position',{name: 'heading', bins: 8}]"]
    with pytest.raises(ConfigError, match=r"seed='3' is invalid: must be an integer"):
        ei_framework.run({"seed": "3"})  # a string stays a string, as ei-run seed="'3'" does
    with pytest.raises(TypeError, match="not the string"):
        ei_framework.run("robots=5")
