"""``examples/env_numpy_policy.py`` runs end to end (tiny settings) and prints its comparison table."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

pytest.importorskip("pettingzoo")

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "env_numpy_policy.py"


def test_the_example_trains_and_prints_the_table(tmp_path):
    done = subprocess.run(
        [
            sys.executable,
            str(EXAMPLE),
            "--minutes",
            "0",
            "--robots",
            "6",
            "--duration",
            "30",
            "--eval-seeds",
            "2",
        ],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert done.returncode == 0, done.stderr
    lines = done.stdout.splitlines()
    assert lines[0].startswith("training run seed 1000: ")
    rows = [line for line in lines if line.startswith("| ") and "---" not in line]
    assert rows[0].startswith("| learner | letters placed (window) |")
    assert [row.split(" | ")[0] for row in rows[1:]] == [
        "| numpy linear bandit via ei_framework.env (1 training runs)",
        "| stateless_q (built-in)",
        "| original (fixed method)",
    ]
    assert "6 robots, 30 s, paper_base actions, seeds 0..1" in done.stdout
