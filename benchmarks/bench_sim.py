"""Simulation benchmark: the whole warehouse run (kernel + Python loop) against the kernel alone.

Prints one markdown table. Every row simulates the reference world with the ``original`` method and the
``simple`` allocator: 5 to 100 robots on the reference map, and 1000 robots on the reference map scaled
to the same density (``layout.scaled(WorldConfig(), factor=1000 / 20)``: map sides x sqrt(50), stations
and buckets x 50).

Columns:

* letters placed, conflicts, kernel steps: from the run's summary record (seed-median);
* loop wall s, sim-s per wall-s: the record's ``wall_seconds``, the simulation loop only (world building
  and robot placement excluded);
* ``ei-run`` wall s: the whole ``ei-run robots=N ...`` process, timed from outside in a temporary
  directory (interpreter and Hydra start-up, the editable install's rebuild check on import, world
  building, the run, writing results.jsonl) -- this is what a user waits for;
* kernel alone: a ``_kernel.Fleet`` with the same robots, buckets and kernel parameters, stepped for the
  same duration with no Python warehouse: every robot gets a random reachable ``move_to`` goal and a new
  one at each arrival, conflicts and stuck robots evade by the kernel's reflex (the original method's
  answer). Robots never carry buckets here, so the kernel alone does a little less collision work than
  the run; it is the floor the run cannot go below;
* overhead: loop wall / kernel-alone wall, i.e. what the Python warehouse costs on top of the stepping.

Each seed's run and its kernel-alone baseline are timed ``--repeats`` times (default 3) and the fastest is
kept: the runs are deterministic, so on this shared machine the spread between repeats (5-10 %, more when
another job runs) is other processes' doing, and the fastest repeat is the least disturbed measurement. The
table is the median of those over ``--seeds`` seeds. ``ei-run`` is timed once per seed.

Targets (loop only, this project's 2-core machine): >= 10 000 sim-s per wall-s at 20 robots, >= 2 000 at
100 and >= 100 at 1000.

Usage: python benchmarks/bench_sim.py [--quick] [--seeds K] [--repeats R]
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass

# ei_framework sets this too, but isort puts numpy first, and OpenBLAS reads it only when numpy loads: without
# it here an OpenBLAS worker thread spins beside the timed runs (this machine has two cores).
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np

from ei_framework import _kernel
from ei_framework.api import ALLOCATORS, METHODS, build_params
from ei_framework.sim.motion import MotionConfig
from ei_framework.sim.run_spec import PluginChoice, RunSpec
from ei_framework.sim.simulation import LOG_DRAIN_INTERVAL_S, Simulation
from ei_framework.world.config import WorldConfig
from ei_framework.world.layout import scaled

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from learning_overhead import learning_table

REFERENCE_ROBOTS = 20  # the density of the scaled map: 20 robots per reference map
TARGETS = {20: 10_000.0, 100: 2_000.0, 1000: 100.0}  # robots -> loop sim-s per wall-s
EI_RUN_SIZES = {20, 100}  # plus every reference-map size in a full run


@dataclass(frozen=True)
class Case:
    """One table row: fleet size, world and simulated seconds."""

    robots: int
    world: WorldConfig
    map_name: str
    duration_s: float
    ei_run: bool


@dataclass(frozen=True)
class Measurement:
    """Seed-medians of one row."""

    letters_window: float
    conflicts: float
    kernel_steps: float
    loop_wall_s: float
    kernel_wall_s: float
    ei_run_wall_s: float | None


def cases(quick: bool) -> list[Case]:
    """The rows of the table; --quick keeps three sizes and shortens every run."""
    reference = WorldConfig()
    big = scaled(reference, factor=1000 / REFERENCE_ROBOTS)
    big_name = f"scaled x{1000 // REFERENCE_ROBOTS} ({big.map_width:.0f} x {big.map_height:.0f})"
    if quick:
        small = [Case(n, reference, "reference", 120.0, n in EI_RUN_SIZES) for n in (5, 20, 100)]
        return [*small, Case(1000, big, big_name, 20.0, False)]  # --quick: 20 s only
    small = [Case(n, reference, "reference", 600.0, True) for n in (5, 10, 20, 40, 60, 100)]
    # 600 s at 1000 robots costs about 20 s of loop and 10 s of kernel alone: affordable, so no shortcut.
    return [*small, Case(1000, big, big_name, 600.0, False)]


def run_spec(case: Case, seed: int) -> RunSpec:
    """The RunSpec ``ei-run`` builds for the same case: default motion, original method, simple allocator."""
    allocator, method = ALLOCATORS.get("simple"), METHODS.get("original")
    return RunSpec(
        world=case.world,
        motion=MotionConfig(),
        allocator=PluginChoice("simple", build_params(allocator, "allocator", {})),
        method=PluginChoice("original", build_params(method, "method", {})),
        robots=case.robots,
        seed=seed,
        duration_s=case.duration_s,
        window_s=case.duration_s / 2,
    )


def kernel_alone_wall(sim: Simulation, duration_s: float, seed: int) -> float:
    """Wall seconds of stepping a bare fleet with the run's robots, buckets and parameters for duration_s."""
    world = sim.spec.world
    params = sim.fleet.params
    robots = np.array(sim.fleet.positions)
    fleet = _kernel.Fleet(
        params,
        _kernel.Discs(robots, np.full(len(robots), world.robot_radius)),
        _kernel.Discs(np.array(sim.fleet.bucket_positions), np.full(world.n_buckets, world.bucket_radius)),
    )
    commit = params.conflict_commit
    fleet.set_reflex(-1, _kernel.CONFLICT, _kernel.Reflex(_kernel.REFLEX_EVADE, commit))
    fleet.set_reflex(-1, _kernel.BLOCKED, _kernel.Reflex(_kernel.REFLEX_EVADE, 0.0))
    rng = np.random.default_rng(seed)
    r = world.robot_radius
    low, high = (r, r), (world.map_width - r, world.map_height - r)
    goals = rng.uniform(low, high, size=(len(robots), 2))
    for i, (x, y) in enumerate(goals):
        fleet.move_to(i, float(x), float(y))
    started = time.perf_counter()
    drain_at = 0.0
    while drain_at < duration_s:
        # The event log is drained as often as the simulation loop drains it, to bound its memory alike.
        drain_at = min(drain_at + LOG_DRAIN_INTERVAL_S, duration_s)
        while (event := fleet.advance(drain_at)) is not None:
            robot = event[1]
            if event[2] in (_kernel.ARRIVED, _kernel.COMMAND_DONE):
                x, y = rng.uniform(low, high)
                fleet.move_to(robot, float(x), float(y))
            else:  # no reflex ever asks; keep the robot busy rather than stall if one did
                fleet.begin_evade(robot, commit)
        fleet.drain_log()
    return time.perf_counter() - started


def ei_run_wall(case: Case, seed: int) -> tuple[float, dict]:
    """Wall seconds of a whole ``ei-run`` process for the case, and its results record."""
    exe = shutil.which("ei-run") or os.path.join(os.path.dirname(sys.executable), "ei-run")
    with tempfile.TemporaryDirectory(prefix="bench_sim_") as tmp:
        command = [
            exe,
            f"robots={case.robots}",
            f"seed={seed}",
            f"duration={case.duration_s}",
            f"window={case.duration_s / 2}",
            "hydra.run.dir=.",
        ]
        started = time.perf_counter()
        subprocess.run(command, cwd=tmp, check=True, capture_output=True, text=True)
        wall = time.perf_counter() - started
        with open(os.path.join(tmp, "results.jsonl")) as f:
            record = json.loads(f.readline())
    return wall, record


def _results(summary: dict) -> str:
    """Everything a run reports except its timing, as JSON (so NaN fields compare equal to themselves)."""
    return json.dumps({k: v for k, v in summary.items() if k != "wall_seconds"}, sort_keys=True, default=str)


def fastest_run(case: Case, seed: int, repeats: int) -> tuple[Simulation, dict]:
    """The seed's run ``repeats`` times: the last simulation and the summary of the fastest loop.

    Runs are deterministic, so the repeats differ only in how much else the shared machine was doing; the
    fastest is the least disturbed measurement of the same work. Each repeat's results must agree.
    """
    best: dict | None = None
    for _ in range(repeats):
        sim = Simulation(run_spec(case, seed))
        summary = sim.run()
        if best is not None and _results(summary) != _results(best):
            raise RuntimeError(f"{case.robots} robots, seed {seed}: a repeated run gave other results")
        if best is None or summary["wall_seconds"] < best["wall_seconds"]:
            best = summary
    assert best is not None
    return sim, best


def measure(case: Case, seeds: int, repeats: int) -> Measurement:
    """Run every seed of a row (the fastest of ``repeats`` runs each); return the medians over seeds."""
    letters, conflicts, steps, loop, kernel, process = [], [], [], [], [], []
    for seed in range(seeds):
        sim, summary = fastest_run(case, seed, repeats)
        letters.append(summary["letters_placed_window"])
        conflicts.append(summary["conflicts"])
        steps.append(summary["kernel_steps"])
        loop.append(summary["wall_seconds"])
        kernel.append(min(kernel_alone_wall(sim, case.duration_s, seed) for _ in range(repeats)))
        if case.ei_run:
            wall, record = ei_run_wall(case, seed)
            if record["letters_placed_window"] != summary["letters_placed_window"]:
                raise RuntimeError(
                    f"{case.robots} robots, seed {seed}: ei-run placed {record['letters_placed_window']} "
                    f"letters, the in-process run {summary['letters_placed_window']}; they should agree"
                )
            process.append(wall)
    med = statistics.median
    return Measurement(
        med(letters), med(conflicts), med(steps), med(loop), med(kernel), med(process) if process else None
    )


def fmt_rate(sim_s: float, wall_s: float) -> str:
    """Simulated seconds per wall second, with thousands separators."""
    return f"{sim_s / wall_s:,.0f}" if wall_s > 0 else "inf"


def fmt_count(x: float) -> str:
    """A (median) count; halves appear with an even number of seeds."""
    return f"{x:,.0f}" if float(x).is_integer() else f"{x:,.1f}"


def row(case: Case, m: Measurement) -> str:
    """One markdown table row."""
    d = case.duration_s
    rate = d / m.loop_wall_s
    target = TARGETS.get(case.robots)
    verdict = "" if target is None else ("PASS" if rate >= target else "FAIL")
    if m.ei_run_wall_s is None:
        process = "n/a | n/a"
    else:
        process = f"{m.ei_run_wall_s:.2f} | {fmt_rate(d, m.ei_run_wall_s)}"
    cells = [
        str(case.robots),
        f"{case.map_name}, {d:.0f} s",
        fmt_count(m.letters_window),
        fmt_count(m.conflicts),
        fmt_count(m.kernel_steps),
        f"{m.loop_wall_s:.3f}",
        fmt_rate(d, m.loop_wall_s),
        process,
        f"{m.kernel_wall_s:.3f}",
        fmt_rate(d, m.kernel_wall_s),
        f"{m.loop_wall_s / m.kernel_wall_s:.2f}",
        "" if target is None else f">= {target:,.0f}",
        verdict,
    ]
    return "| " + " | ".join(cells) + " |"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--quick", action="store_true", help="fewer sizes, shorter runs")
    parser.add_argument("--seeds", type=int, default=1, help="median over this many seeds (default 1)")
    parser.add_argument(
        "--repeats",
        type=int,
        default=3,
        help="time each seed's run and its kernel-alone baseline this many times and keep the fastest "
        "(default 3)",
    )
    parser.add_argument("--learning-only", action="store_true", help="print only the learning-overhead table")
    parser.add_argument(
        "--learning-repeats", type=int, default=3, help="median over this many runs per learning row"
    )
    args = parser.parse_args()
    if args.seeds < 1:
        parser.error("--seeds must be >= 1")
    if args.repeats < 1:
        parser.error("--repeats must be >= 1")
    if args.learning_repeats < 1:
        parser.error("--learning-repeats must be >= 1")

    started = time.perf_counter()
    load_before = os.getloadavg()[0]
    header = [
        "robots",
        "map, simulated",
        "letters placed (window)",
        "conflicts",
        "kernel steps",
        "loop wall s",
        "sim-s / wall-s (loop)",
        "ei-run wall s",
        "sim-s / wall-s (ei-run)",
        "kernel-alone wall s",
        "sim-s / wall-s (kernel alone)",
        "overhead (loop / kernel)",
        "target (loop)",
        "PASS/FAIL",
    ]
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    learning_duration = 120.0 if args.quick else 600.0
    learning_base = run_spec(Case(100, WorldConfig(), "reference", learning_duration, False), 0)
    learning_lines = learning_table(learning_base, args.learning_repeats)
    print("  learning rows done", file=sys.stderr)
    if args.learning_only:
        print(
            f"Learning overhead: 100 robots, reference map, {learning_duration:g} s, seed 0, "
            f"median of {args.learning_repeats} run(s) per row.\n"
        )
        print("\n".join(learning_lines))
        return 0
    for case in cases(args.quick):
        lines.append(row(case, measure(case, args.seeds, args.repeats)))
        print(f"  {case.robots} robots done ({time.perf_counter() - started:.0f} s)", file=sys.stderr)

    print(
        "Simulation benchmark: original method, simple allocator, dt reference, window the last half of the "
        f"run (median of {args.seeds} seed(s), each the fastest of {args.repeats} run(s), loop and kernel "
        "alone)."
    )
    print()
    print("\n".join(lines))
    print()
    print(
        "loop = the record's wall_seconds (simulation loop only). ei-run = the whole process "
        "(start-up, rebuild check, world building, run, results file). kernel alone = bare Fleet, same "
        "robots and buckets, random move_to goals, evade reflexes. ei-run is not timed for the "
        "1000-robot row (its map needs five world.* overrides and the loop alone is timed above)."
    )
    print()
    print(
        f"Learning overhead: 100 robots, reference map, {learning_duration:g} s, seed 0, "
        f"median of {args.learning_repeats} run(s) per row."
    )
    print()
    print("\n".join(learning_lines))
    # Timings on a shared 2-core machine roughly double when other jobs run; the load says how busy it was.
    print(
        f"Benchmark wall time: {time.perf_counter() - started:.0f} s; 1-minute load average "
        f"{load_before:.2f} at start, {os.getloadavg()[0]:.2f} at end ({os.cpu_count()} CPUs)."
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
