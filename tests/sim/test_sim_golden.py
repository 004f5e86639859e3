"""Golden files: the summaries of two short seeded runs are pinned in golden/.

Rule: a golden file changes only when a commit says why (which behaviour changed, and that it was meant).
To regenerate them after such a change:

    EI_UPDATE_GOLDEN=1 pytest tests/sim/test_sim_golden.py

* ``default_short.json``: reference world and motion, simple allocator, original method, 20 robots, 60 s,
  seed 0, measurement window 30 s.
* ``greedy_short.json``: the greedy world as ``ei-run world=greedy`` composes it (waypoint layout, the
  driver's motion and conflict commitment, ``greedy_reference``), 20 robots, seed 0, a 100-s warm-up (instead
  of 400 s, to stay short; the reset still happens) then 150 measured s, window 75 s: long enough for words
  to be completed after the reset.

wall_seconds and config are excluded (they are not results of the simulation).
"""

from __future__ import annotations

import json
import os
from pathlib import Path

import pytest

from ei_framework.sim.run_spec import RunSpec
from ei_framework.sim.simulation import Simulation
from tests.sim.simkit import comparable, make_spec
from tests.sim.test_sim_greedy import greedy_spec

GOLDEN = Path(__file__).parent / "golden"


def default_spec() -> RunSpec:
    return make_spec(robots=20, duration_s=60.0, window_s=30.0, seed=0)


def greedy_short_spec() -> RunSpec:
    return greedy_spec("robots=20", "seed=0", "warmup=100", "duration=150", "window=75")


def golden_run(spec: RunSpec) -> dict:
    # A JSON round trip makes tuples lists and keys strings, as in the stored file.
    return json.loads(json.dumps(comparable(Simulation(spec).run())))


@pytest.mark.parametrize(
    ("name", "spec"), [("default_short", default_spec), ("greedy_short", greedy_short_spec)]
)
def test_summary_matches_the_golden_file(name, spec):
    summary = golden_run(spec())
    golden = GOLDEN / f"{name}.json"
    if os.environ.get("EI_UPDATE_GOLDEN") == "1":
        golden.write_text(json.dumps(summary, indent=2, sort_keys=True) + "\n")
    expected = json.loads(golden.read_text())
    assert summary == expected
