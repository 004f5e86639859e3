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

``--world greedy`` times the greedy world instead (``ei-run world=greedy`` with that version's defaults,
``docs/greedy-world.md``): a run is then its 400-s warm-up and the measured ``--duration``, and both count,
on our side and on Java's. Its Java command is the greedy runner (``docs/greedy-world.md``, "Measuring the
Java greedy world"), e.g. ``--java-command 'bash /work/javaref/greedy/run.sh --plain {robots} {seed}'``,
which prints ``warmup_wall_s=`` and ``loop_wall_s=`` (JVM start and world build excluded) and
``sim_time_s=``, the simulated seconds of both; the Java rate is ``sim_time_s`` over their sum.

The three are run in turn for each seed, each the fastest of ``--repeats`` (the runs are deterministic, so
repeats differ only by what else the machine does). Each cell is the median over seeds. Without
``--baseline-python`` the baseline columns stay empty.

Targets: this install at least as fast per simulated second as the baseline at 20 and 100 robots; at least
30x the Java loop at 20 robots and 20x at 100 in the simple world, 20x at both in the greedy world.

Usage: python benchmarks/bench_versus.py --baseline-python /path/to/old/venv/bin/python
       [--java-command 'bash java_loop.sh {robots} {seed}'] [--robots 20,100] [--seeds 3] [--repeats 3]
       [--world greedy]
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

# world -> robots -> minimum speed-up over the Java loop
JAVA_TARGETS = {"simple": {20: 30.0, 100: 20.0}, "greedy": {20: 20.0, 100: 20.0}}
# Config overrides that choose the world; each version's own defaults do the rest.
WORLD_OVERRIDES = {"simple": [], "greedy": ["world=greedy"]}

# Runs in either interpreter: only the composed-config path that every version of ei-run has.
WORKER = r"""
import json, sys
from hydra import compose, initialize_config_dir
from omegaconf import OmegaConf
from ei_framework.cli.conf_dir import conf_dir
from ei_framework.cli.run_config import specs_from_config
from ei_framework.sim.simulation import Simulation
robots, seed, duration, repeats = int(sys.argv[1]), int(sys.argv[2]), float(sys.argv[3]), int(sys.argv[4])
world = sys.argv[5:]  # the overrides that choose the world
overrides = [*world, f"robots={robots}", f"seed={seed}", f"duration={duration}", f"window={duration / 2}"]
with initialize_config_dir(config_dir=str(conf_dir()), version_base=None):
    cfg = compose("config", overrides=overrides)
warmup = float(cfg.get("warmup", 0.0))  # versions without a warm-up key run none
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
result = {k: best[k] for k in ("run_seconds", "wall_seconds", "kernel_steps", "letters_placed")}
print(json.dumps({**result, "simulated_seconds": warmup + duration}))
"""


def python_loop(python: str, robots: int, seed: int, duration: float, repeats: int, world: str) -> dict:
    """The fastest of ``repeats`` run timings (loop and summary) of one configuration in that interpreter."""
    env = dict(os.environ, OPENBLAS_NUM_THREADS="1")
    out = subprocess.run(
        [python, "-c", WORKER, str(robots), str(seed), str(duration), str(repeats), *WORLD_OVERRIDES[world]],
        check=True,
        capture_output=True,
        text=True,
        env=env,
        cwd="/",
    )
    return json.loads(out.stdout.strip().splitlines()[-1])


def java_loop(template: str, robots: int, seed: int, repeats: int, world: str) -> float:
    """Simulated seconds per wall second of the fastest of ``repeats`` Java runs from the command template.

    The simple world's command times a 600-s loop; the greedy world's adds its warm-up, and both its
    timings and its simulated seconds (``sim_time_s``) count.
    """
    keys = ("loop_wall_s",) if world == "simple" else ("warmup_wall_s", "loop_wall_s", "sim_time_s")
    best = 0.0
    for _ in range(repeats):
        out = subprocess.run(
            shlex.split(template.format(robots=robots, seed=seed)), check=True, capture_output=True, text=True
        ).stdout
        values = {}
        for key in keys:
            match = re.search(rf"^{key}=([0-9.eE+-]+)$", out, re.MULTILINE)
            if match is None:
                raise RuntimeError(f"--java-command printed no {key}= line: {out!r}")
            values[key] = float(match.group(1))
        if world == "simple":
            rate = 600.0 / values["loop_wall_s"]
        else:
            rate = values["sim_time_s"] / (values["warmup_wall_s"] + values["loop_wall_s"])
        best = max(best, rate)
    return best


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--baseline-python", help="interpreter of the baseline install (optional)")
    parser.add_argument("--java-command", help="command template with {robots} and {seed}")
    parser.add_argument("--robots", default="20,100", help="comma list of fleet sizes (default 20,100)")
    parser.add_argument("--seeds", type=int, default=3, help="seeds 1..K per size (default 3)")
    parser.add_argument(
        "--repeats", type=int, default=3, help="fastest of this many runs per cell (default 3)"
    )
    parser.add_argument("--duration", type=float, default=600.0, help="simulated s per run (default 600)")
    parser.add_argument(
        "--world",
        choices=sorted(WORLD_OVERRIDES),
        default="simple",
        help="simple (the default ei-run config) or greedy (ei-run world=greedy, warm-up included)",
    )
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
            ours.append(python_loop(sys.executable, robots, seed, args.duration, args.repeats, args.world))
            if args.baseline_python:
                base.append(
                    python_loop(args.baseline_python, robots, seed, args.duration, args.repeats, args.world)
                )
            if args.java_command:
                java.append(java_loop(args.java_command, robots, seed, args.repeats, args.world))
        med = statistics.median
        simulated = ours[0]["simulated_seconds"]
        rate = simulated / med([r["run_seconds"] for r in ours])
        base_cells = ["-", "-", "-"]
        verdicts = []
        if base:
            base_rate = base[0]["simulated_seconds"] / med([r["run_seconds"] for r in base])
            base_cells = [
                f"{base_rate:,.0f}",
                f"{rate / base_rate:.2f}",
                f"{med([r['kernel_steps'] for r in base]):,.0f}",
            ]
            verdicts.append("PASS" if rate >= base_rate else "FAIL")
        java_cells = ["-", "-", "-"]
        if java:
            java_rate = med(java)
            target = JAVA_TARGETS[args.world].get(robots)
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
                    base_cells[0],
                    base_cells[1],
                    f"{med([r['kernel_steps'] for r in ours]):,.0f}",
                    base_cells[2],
                    *java_cells,
                    " / ".join(verdicts) or "-",
                ]
            )
            + " |"
        )
        print(f"  {robots} robots done ({time.perf_counter() - started:.0f} s)", file=sys.stderr)
    world = "default ei-run config" if args.world == "simple" else "ei-run world=greedy, warm-up included"
    print(
        f"Speed side by side: {world}, original method, {args.duration:g} s measured, "
        f"seeds 1..{args.seeds}, median of seeds, each the fastest of {args.repeats}; "
        f"baseline {args.baseline_python or 'none'}."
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
