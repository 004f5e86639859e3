"""Soak benchmark: a simulation's memory must stay flat however long it runs (issue 13, finding 6).

Runs each soak case in a fresh child process, which samples its own resident set size (``VmRSS``) and the
simulated time from a thread every 0.2 wall seconds, and reports its peak (``VmHWM``) at the end. The table
gives RSS once 600 simulated seconds have passed (world built, robots moving, the first log drains and
timeline bins done), the peak, their ratio, and whether that is within 1.2x.

Cases (``ei-run`` configs, default window 300 s):

* ``original``: 100 robots for 72 000 simulated s (the reference's fixed method; kernel reflexes);
* ``multistate_q``: 60 robots for 36 000 s, learning over the relative actions with the position state
  (Figure 7's line), decided by the kernel learner;
* ``multistate_q python``: the same learner on the Python path (``use_kernel_learner=false``), where the
  coordinator's own books must stay bounded too (shorter: the Python path is slower).

Then the same configs on a shorter run (``--check-duration``, default 1 800 s) are compared with the
unbounded reference computation of the learning tables (every event of the run kept and sorted at the end;
``tests/sim/simkit.py: whole_run_tables``): ``same`` means equal to the last bit.

Usage: python benchmarks/bench_memory.py [--scale F] [--check-duration S]
``--scale 0.1`` runs every soak a tenth as long (a quick check that the script works).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import threading
import time
from pathlib import Path
from typing import Any

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np
from hydra import compose, initialize_config_dir
from omegaconf import OmegaConf

from ei_framework.cli.conf_dir import conf_dir
from ei_framework.cli.run_config import specs_from_config
from ei_framework.sim.simulation import Simulation

REPO = Path(__file__).resolve().parents[1]
SETTLED_S = 600.0
LIMIT = 1.2
CASES: dict[str, tuple[list[str], float]] = {
    # name: (ei-run overrides, soak duration s)
    "original, 100 robots": (["robots=100"], 72_000.0),
    "multistate_q, 60 robots": (["robots=60", "+line=multistate_q_relative_position"], 36_000.0),
    "multistate_q python, 60 robots": (
        ["robots=60", "+line=multistate_q_relative_position", "use_kernel_learner=false"],
        7_200.0,
    ),
}


def composed(overrides: list[str], duration: float) -> dict[str, Any]:
    with initialize_config_dir(version_base="1.3", config_dir=str(conf_dir()), job_name="bench_memory"):
        cfg = compose(config_name="config", overrides=[*overrides, f"duration={duration}"])
    plain = OmegaConf.to_container(cfg, resolve=True)
    assert isinstance(plain, dict)
    plain.pop("hydra", None)
    return {str(k): v for k, v in plain.items()}


def _status_kb(field: str) -> int:
    for line in Path("/proc/self/status").read_text().splitlines():
        if line.startswith(field + ":"):
            return int(line.split()[1])
    raise RuntimeError(f"no {field} in /proc/self/status")


def soak_child(overrides: list[str], duration: float) -> dict[str, Any]:
    """In the child: run one case, sampling (simulated s, RSS MB) from a thread."""
    sim = Simulation(specs_from_config(composed(overrides, duration))[0])
    samples: list[tuple[float, float]] = []
    done = threading.Event()

    def sample() -> None:
        while not done.wait(0.2):
            samples.append((float(sim.fleet.time), _status_kb("VmRSS") / 1024))

    thread = threading.Thread(target=sample, daemon=True)
    thread.start()
    started = time.perf_counter()
    summary = sim.run()
    done.set()
    thread.join()
    samples.append((float(sim.fleet.time), _status_kb("VmRSS") / 1024))
    return {
        "samples": samples,
        "peak_mb": _status_kb("VmHWM") / 1024,
        "wall_s": time.perf_counter() - started,
        "conflicts": summary["conflicts"],
    }


def run_soak(overrides: list[str], duration: float) -> dict[str, Any]:
    """One case in a fresh process, so that its peak RSS is its own."""
    out = subprocess.run(
        [sys.executable, __file__, "--child", json.dumps([overrides, duration])],
        check=True,
        capture_output=True,
        text=True,
    )
    return json.loads(out.stdout.splitlines()[-1])


def check_against_reference(overrides: list[str], duration: float) -> bool:
    """The streaming learning tables equal the whole-run computation on a run of ``duration`` s."""
    sys.path.insert(0, str(REPO))
    from tests.sim.simkit import whole_run_tables

    sim = Simulation(specs_from_config(composed(overrides, duration))[0], trace_decisions=True)
    chunks: list[np.ndarray] = []
    sim.log_listener = chunks.append
    summary = sim.run()
    spec = sim.spec
    expected = whole_run_tables(
        chunks, spec.robots, sim.coordinator, spec.duration_s - spec.window_s, summary["sim_seconds"]
    )
    return {k: summary["learning"][k] for k in expected} == expected


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scale", type=float, default=1.0, help="fraction of each soak's duration")
    parser.add_argument("--check-duration", type=float, default=1800.0, help="s, the reference comparison")
    parser.add_argument("--child", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.child:
        overrides, duration = json.loads(args.child)
        print(json.dumps(soak_child(overrides, duration)))
        return

    print(
        "| case | simulated s | RSS at 600 s (MB) | peak RSS (MB) | peak / RSS at 600 s | within 1.2x "
        "| loop wall s | same tables as whole-run reference |"
    )
    print("| --- | ---: | ---: | ---: | ---: | --- | ---: | --- |")
    for name, (overrides, duration) in CASES.items():
        duration = max(2 * SETTLED_S, duration * args.scale)
        result = run_soak(overrides, duration)
        settled = next(rss for t, rss in result["samples"] if t >= SETTLED_S)
        ratio = result["peak_mb"] / settled
        within = "yes" if ratio <= LIMIT else "NO"
        agrees = check_against_reference(overrides, min(args.check_duration, duration))
        same = "same" if agrees else "DIFFERENT"
        print(
            f"| {name} | {duration:,.0f} | {settled:.0f} | {result['peak_mb']:.0f} | {ratio:.2f} "
            f"| {within} | {result['wall_s']:.0f} | {same} |",
            flush=True,
        )
    print(f"\n(reference comparison on {args.check_duration:,.0f}-s runs of the same configs)")


if __name__ == "__main__":
    main()
