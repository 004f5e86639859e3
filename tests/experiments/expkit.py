"""Helpers of the experiment tests: the expected lines of every figure and a way to run ei-run / ei-report."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

PAPER_ROBOTS = [10, 20, 30, 40, 50, 60, 70, 80, 90, 100]

# line -> (learner, actions, method, method.duration_ms or None, state, gothru)
LINES = {
    "original": ("fixed", "none", "original", None, [], False),
    "best_evade_20": ("fixed", "none", "best_evade", 20, [], False),
    "repel_20": ("fixed", "none", "repel", 20, [], False),
    "noise_20": ("fixed", "none", "noise", 20, [], False),
    "aggression_20": ("fixed", "none", "aggression", 20, [], False),
    "best_evade_200": ("fixed", "none", "best_evade", 200, [], False),
    "best_evade_2000": ("fixed", "none", "best_evade", 2000, [], False),
    "repel_200": ("fixed", "none", "repel", 200, [], False),
    "noise_500": ("fixed", "none", "noise", 500, [], False),
    "aggression_2000": ("fixed", "none", "aggression", 2000, [], False),
    "random_paper_base": ("random", "paper_base", "original", None, [], False),
    "stateless_q_paper_base": ("stateless_q", "paper_base", "original", None, [], False),
    "random_paper_auc": ("random", "paper_auc", "original", None, [], False),
    "stateless_q_paper_auc": ("stateless_q", "paper_auc", "original", None, [], False),
    "stateless_q_paper_auc_be2000": ("stateless_q", "paper_auc_be2000", "original", None, [], False),
    "stateless_q_paper_learned": ("stateless_q", "paper_learned", "original", None, [], False),
    "hierarchical_q_paper_sweep": ("hierarchical_q", "paper_sweep", "original", None, [], False),
    "random_absolute": ("random", "absolute", "original", None, [], False),
    "stateless_q_absolute": ("stateless_q", "absolute", "original", None, [], False),
    "multistate_q_absolute_heading": ("multistate_q", "absolute", "original", None, ["heading"], False),
    "multistate_q_absolute_position": ("multistate_q", "absolute", "original", None, ["position"], False),
    "random_relative": ("random", "relative", "original", None, [], False),
    "stateless_q_relative": ("stateless_q", "relative", "original", None, [], False),
    "multistate_q_relative_position": ("multistate_q", "relative", "original", None, ["position"], False),
    "multistate_q_relative_heading": ("multistate_q", "relative", "original", None, ["heading"], False),
    "multistate_q_relative_position_heading": (
        "multistate_q",
        "relative",
        "original",
        None,
        ["position", "heading"],
        False,
    ),
    "gothru_original": ("fixed", "none", "original", None, [], True),
}

# experiment -> (lines, replications)
FIGURES = {
    "fig2": (
        [
            "original",
            "best_evade_20",
            "repel_20",
            "noise_20",
            "aggression_20",
            "random_paper_base",
            "stateless_q_paper_base",
        ],
        60,
    ),
    "fig3": (
        [
            "original",
            "best_evade_200",
            "repel_200",
            "noise_500",
            "aggression_2000",
            "random_paper_auc",
            "stateless_q_paper_auc",
        ],
        60,
    ),
    "fig4": (
        ["best_evade_200", "best_evade_2000", "stateless_q_paper_auc", "stateless_q_paper_auc_be2000"],
        60,
    ),
    "fig5": (["stateless_q_paper_auc", "stateless_q_paper_learned", "hierarchical_q_paper_sweep"], 60),
    "fig6": (
        [
            "original",
            "random_absolute",
            "stateless_q_absolute",
            "multistate_q_absolute_heading",
            "multistate_q_absolute_position",
        ],
        10,
    ),
    "fig7": (
        [
            "random_relative",
            "stateless_q_relative",
            "multistate_q_relative_position",
            "multistate_q_relative_heading",
            "multistate_q_relative_position_heading",
        ],
        10,
    ),
    "fig8": (["hierarchical_q_paper_sweep", "gothru_original"], 60),
}


def console(name: str) -> list[str]:
    """The command of a console script beside the interpreter (or on PATH); ei-report falls back to -m."""
    beside = Path(sys.executable).with_name(name)
    found = str(beside) if beside.exists() else shutil.which(name)
    if found:
        return [found]
    if name == "ei-report":
        return [sys.executable, "-m", "ei_framework.cli.report"]
    pytest.fail(f"{name} is not installed beside the interpreter or on PATH")


def run(command: list[str], cwd: Path, timeout: float = 120) -> subprocess.CompletedProcess[str]:
    """Run a command, fail the test with its stderr if it exits non-zero."""
    done = subprocess.run(command, cwd=cwd, capture_output=True, text=True, timeout=timeout)
    assert done.returncode == 0, f"{' '.join(command)} failed ({done.returncode}):\n{done.stderr[-3000:]}"
    return done
