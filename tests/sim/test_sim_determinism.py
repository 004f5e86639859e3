"""A RunSpec fixes a run: the same spec twice gives the same summary, another seed another one.

The greedy world's allocator keeps sets and dicts of its books; a run must not depend on Python's string
hashing, which changes from process to process: ``ei-run world=greedy`` in a process with another
``PYTHONHASHSEED`` gives the record of the same run here.
"""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path

from ei_framework.sim.simulation import Simulation
from tests.experiments.expkit import console
from tests.sim.simkit import comparable, make_spec
from tests.sim.test_sim_greedy import greedy_spec


def test_same_spec_same_summary():
    spec = make_spec(robots=20, duration_s=40.0, window_s=20.0, seed=7)
    assert comparable(Simulation(spec).run()) == comparable(Simulation(spec).run())


def test_different_seeds_differ():
    a = comparable(Simulation(make_spec(robots=20, duration_s=40.0, window_s=20.0, seed=7)).run())
    b = comparable(Simulation(make_spec(robots=20, duration_s=40.0, window_s=20.0, seed=8)).run())
    a.pop("seed"), b.pop("seed")
    assert a["distance"] != b["distance"]
    assert a != b


GREEDY_RUN = ("world=greedy", "robots=20", "seed=4", "warmup=20", "duration=60", "window=30")


def test_a_greedy_run_is_the_same_in_another_process_with_another_string_hash(tmp_path: Path):
    here = comparable(Simulation(greedy_spec(*GREEDY_RUN[1:])).run())
    env = os.environ | {"PYTHONHASHSEED": "1" if os.environ.get("PYTHONHASHSEED") != "1" else "2"}
    done = subprocess.run(
        [*console("ei-run"), *GREEDY_RUN, f"hydra.run.dir={tmp_path}"],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert done.returncode == 0, done.stderr[-3000:]
    (line,) = (tmp_path / "results.jsonl").read_text().splitlines()
    there = comparable(json.loads(line))
    assert there == json.loads(json.dumps(here))  # JSON made the tuples lists
    assert here["letters_placed"] > 0 and here["warmup_seconds"] == 20.0
