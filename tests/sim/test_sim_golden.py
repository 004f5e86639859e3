"""Golden file: the summary of one short seeded run is pinned in golden/default_short.json.

Rule: the golden file changes only when a commit says why (which behaviour changed, and that it was meant).
To regenerate it after such a change:

    EI_UPDATE_GOLDEN=1 pytest tests/sim/test_sim_golden.py

The run: reference world and motion, simple allocator, original method, 20 robots, 60 s, seed 0,
measurement window 30 s. wall_seconds and config are excluded (they are not results of the simulation).
"""

from __future__ import annotations

import json
import os
from pathlib import Path

from ei_framework.sim.simulation import Simulation
from tests.sim.simkit import comparable, make_spec

GOLDEN = Path(__file__).parent / "golden" / "default_short.json"


def golden_run() -> dict:
    spec = make_spec(robots=20, duration_s=60.0, window_s=30.0, seed=0)
    # A JSON round trip makes tuples lists and keys strings, as in the stored file.
    return json.loads(json.dumps(comparable(Simulation(spec).run())))


def test_summary_matches_the_golden_file():
    summary = golden_run()
    if os.environ.get("EI_UPDATE_GOLDEN") == "1":
        GOLDEN.write_text(json.dumps(summary, indent=2, sort_keys=True) + "\n")
    expected = json.loads(GOLDEN.read_text())
    assert summary == expected
