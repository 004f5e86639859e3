"""Speed side by side in one run on one machine: this install, a baseline install and the Java reference loop.

Machines here differ by 3x from one session to the next, so a speed claim is a ratio measured in one run.
For each robot count and seed this bench times a run of the default ``ei-run`` configuration for
``--duration`` simulated seconds: ``Simulation.run()``, the loop and the summary record. The summary counts
because where work happens moved between versions: session 4's main costed the learning telemetry in the
summary, after the loop (2 ms of a 95-ms run at 20 robots, 14 ms of 460 at 100), today's costs it as the
episodes stream in, inside the loop. The loop alone (the record's ``wall_seconds``) would bill one version
for work the other does after it. The world build is excluded on both sides. It is timed:

* in this interpreter's install;
* in ``--baseline-python``, another interpreter with another install of ei_framework (for example the
  previous main, built in its own virtual environment), through the same composed config, so each side
  runs its own defaults (its own ``dt``);
* optionally in the Java reference through ``--java-command``, a command template with ``{robots}`` and
  ``{seed}`` that runs one 600-s original-world run and prints ``loop_wall_s=<seconds>`` (the Java update
  loop alone, JVM start and world build excluded). Java stays outside this repository; see docs/world.md.

The three are run in turn for each seed, each the fastest of ``--repeats`` (the runs are deterministic, so
repeats differ only by what else the machine does). Each cell is the median over seeds.

Targets: this install at least as fast per simulated second as the baseline at 20 and 100 robots; at least
30x the Java loop at 20 robots and 20x at 100.

Usage: python benchmarks/bench_versus.py --baseline-python /path/to/old/venv/bin/python
       [--java-command 'bash java_loop.sh {robots} {seed}'] [--robots 20,100] [--seeds 3] [--repeats 3]
"""

from __future__ import annotations

import argparse
import json
import os
import re
import shlex
import statistics
import subprocess
import sys
import time

JAVA_TARGETS = {20: 30.0, 100: 20.0}  # robots -> minimum speed-up over the Java loop

# Runs in either interpreter: only the composed-config path that every version of ei-run has.
WORKER = r"""
import json, sys
from hydra import compose, initialize_config_dir
from omegaconf import OmegaConf
from ei_framework.cli.conf_dir import conf_dir
from ei_framework.cli.run_config import specs_from_config
from ei_framework.sim.simulation import Simulation
robots, seed, duration, repeats = int(sys.argv[1]), int(sys.argv[2]), float(sys.argv[3]), int(sys.argv[4])
overrides = [f"robots={robots}", f"seed={seed}", f"duration={duration}", f"window={duration / 2}"]
with initialize_config_dir(config_dir=str(conf_dir()), version_base=None):
    cfg = compose("config", overrides=overrides)
spec = specs_from_config(OmegaConf.to_container(cfg, resolve=True))[0]
import time
best = None
for _ in range(repeats):
    sim = Simulation(spec)
    started = time.perf_counter()
    record = sim.run()
    record["run_seconds"] = time.perf_counter() - started
    if best is None or record["run_seconds"] < best["run_seconds"]:
        best = record
print(json.dumps({k: best[k] for k in ("run_seconds", "wall_seconds", "kernel_steps", "letters_placed")}))
"""


def python_loop(python: str, robots: int, seed: int, duration: float, repeats: int) -> dict:
    """The fastest of ``repeats`` run timings (loop and summary) of one configuration in that interpreter."""
    env = dict(os.environ, OPENBLAS_NUM_THREADS="1")
    out = subprocess.run(
        [python, "-c", WORKER, str(robots), str(seed), str(duration), str(repeats)],
        check=True,
        capture_output=True,
        text=True,
        env=env,
        cwd="/",
    )
    return json.loads(out.stdout.strip().splitlines()[-1])


def java_loop(template: str, robots: int, seed: int, repeats: int) -> float:
    """The fastest of ``repeats`` Java loop timings (seconds) from the command template."""
    best = float("inf")
    for _ in range(repeats):
        out = subprocess.run(
            shlex.split(template.format(robots=robots, seed=seed)), check=True, capture_output=True, text=True
        ).stdout
        match = re.search(r"loop_wall_s=([0-9.eE+-]+)", out)
        if match is None:
            raise RuntimeError(f"--java-command printed no loop_wall_s=: {out!r}")
        best = min(best, float(match.group(1)))
    return best


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--baseline-python", required=True, help="interpreter of the baseline install")
    parser.add_argument("--java-command", help="command template with {robots} and {seed}")
    parser.add_argument("--robots", default="20,100", help="comma list of fleet sizes (default 20,100)")
    parser.add_argument("--seeds", type=int, default=3, help="seeds 1..K per size (default 3)")
    parser.add_argument(
        "--repeats", type=int, default=3, help="fastest of this many runs per cell (default 3)"
    )
    parser.add_argument("--duration", type=float, default=600.0, help="simulated s per run (default 600)")
    args = parser.parse_args()
    if args.java_command and args.duration != 600.0:
        parser.error("the Java command times 600-s runs: keep --duration 600")
    started, load = time.perf_counter(), os.getloadavg()[0]
    header = [
        "robots",
        "ours sim-s/wall-s",
        "baseline sim-s/wall-s",
        "ours / baseline",
        "ours steps",
        "baseline steps",
        "Java sim-s/wall-s",
        "ours / Java",
        "target vs Java",
        "verdict",
    ]
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for robots in (int(x) for x in args.robots.split(",")):
        ours, base, java = [], [], []
        for seed in range(1, args.seeds + 1):
            ours.append(python_loop(sys.executable, robots, seed, args.duration, args.repeats))
            base.append(python_loop(args.baseline_python, robots, seed, args.duration, args.repeats))
            if args.java_command:
                java.append(java_loop(args.java_command, robots, seed, args.repeats))
        med = statistics.median
        rate = args.duration / med([r["run_seconds"] for r in ours])
        base_rate = args.duration / med([r["run_seconds"] for r in base])
        verdicts = ["PASS" if rate >= base_rate else "FAIL"]
        java_cells = ["-", "-", "-"]
        if java:
            java_rate = args.duration / med(java)
            target = JAVA_TARGETS.get(robots)
            java_cells = [
                f"{java_rate:,.0f}",
                f"{rate / java_rate:.1f}x",
                "-" if target is None else f">= {target:g}x",
            ]
            if target is not None:
                verdicts.append("PASS" if rate / java_rate >= target else "FAIL")
        lines.append(
            "| "
            + " | ".join(
                [
                    str(robots),
                    f"{rate:,.0f}",
                    f"{base_rate:,.0f}",
                    f"{rate / base_rate:.2f}",
                    f"{med([r['kernel_steps'] for r in ours]):,.0f}",
                    f"{med([r['kernel_steps'] for r in base]):,.0f}",
                    *java_cells,
                    " / ".join(verdicts),
                ]
            )
            + " |"
        )
        print(f"  {robots} robots done ({time.perf_counter() - started:.0f} s)", file=sys.stderr)
    print(
        f"Speed side by side: default ei-run config, original method, {args.duration:g} s, "
        f"seeds 1..{args.seeds}, median of seeds, each the fastest of {args.repeats}; "
        f"baseline {args.baseline_python}."
    )
    print()
    print("\n".join(lines))
    print()
    print(
        "verdict: ours vs baseline (at least as fast), then ours vs Java (the target multiple) where timed."
    )
    print(
        f"Benchmark wall time {time.perf_counter() - started:.0f} s; 1-minute load average {load:.2f} at "
        f"start, {os.getloadavg()[0]:.2f} at end ({os.cpu_count()} CPUs)."
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
