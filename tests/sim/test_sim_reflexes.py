"""The original method as a kernel reflex and as a Python answer must give identical runs.

The reflex is documented as a pure speed-up: the kernel installs the same evade that
``Original.respond`` installs, at the same point of the same step, drawing the same random numbers.
"""

from __future__ import annotations

import pytest

from ei_framework.sim.simulation import Simulation
from tests.sim.simkit import comparable, make_spec


@pytest.mark.parametrize("seed", [0, 1])
def test_reflex_and_python_answers_give_identical_runs(seed):
    summaries = {}
    for use_reflexes in (True, False):
        spec = make_spec(robots=20, duration_s=60.0, window_s=30.0, seed=seed, use_reflexes=use_reflexes)
        summaries[use_reflexes] = comparable(Simulation(spec).run())
    reflex, python = summaries[True], summaries[False]
    # Python decided every conflict itself in one run and none in the other; nothing else may differ.
    assert reflex.pop("python_decisions") == 0
    assert python.pop("python_decisions") == python["conflicts"] > 0
    assert reflex == python
