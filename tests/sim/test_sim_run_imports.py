"""A run imports nothing: every module it needs is loaded by the time the Simulation is built.

A single ``ei-run`` does one run per process, so a module that a run imports lazily is paid by every such
run and shows up in its loop timing (numpy's ``np.unique`` imports ``numpy.ma`` on its first call: tens of
milliseconds, a tenth of a 600-s run at 20 robots). A fresh interpreter is needed, since the test process
has imported everything already.
"""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

SCRIPT = r"""
import json, sys
from hydra import compose, initialize_config_dir
from omegaconf import OmegaConf
from ei_framework.cli.conf_dir import conf_dir
from ei_framework.cli.run_config import specs_from_config
from ei_framework.sim.simulation import Simulation
with initialize_config_dir(config_dir=str(conf_dir()), version_base=None):
    cfg = compose("config", overrides=sys.argv[1:] + ["duration=200", "window=80", "seed=2"])
sim = Simulation(specs_from_config(OmegaConf.to_container(cfg, resolve=True))[0])
before = set(sys.modules)
sim.run()
print(json.dumps(sorted(set(sys.modules) - before)))
"""


@pytest.mark.parametrize(
    "overrides",
    [
        ["robots=20"],
        ["robots=40", "learner=stateless_q", "actions=paper_base", "use_kernel_learner=false"],
        ["robots=30", "learner=hierarchical_q", "actions=paper_sweep"],
    ],
    ids=["original", "stateless_q_python", "hierarchical_q"],
)
def test_first_run_in_a_process_imports_no_module(overrides: list[str]) -> None:
    out = subprocess.run(
        [sys.executable, "-c", SCRIPT, *overrides], capture_output=True, text=True, check=True, cwd="/"
    )
    assert json.loads(out.stdout.strip().splitlines()[-1]) == []
