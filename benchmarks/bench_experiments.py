"""Experiment benchmark: a reduced paper Figure 2 timed end to end, extrapolated to the whole paper.

Part A runs ``ei-run +experiment=fig2`` (all seven lines, all ten robot counts) with ``--seeds`` seeds per
point (default 5, the paper has 60) under the joblib launcher with ``--cores`` workers, timed from outside:
Hydra start-up, composing every job, the simulations and writing the results.

Part B samples what Figure 2 does not contain -- every other line of Figures 3-8 and every method and
duration of the area-under-curve sweep -- with one seed at 10, 50 and 100 robots, to learn each line's
cost per run (the records' loop ``wall_seconds``; robot counts in between are interpolated linearly).

The extrapolation is: whole-paper wall = overhead x (sum over experiments, lines and robot counts of the
paper's seeds x the cost per run) / cores, where overhead = Part A's wall x cores / its summed loop time
(start-up, composition, idle workers). The paper's seed counts: Figures 2-5 60, Figures 6-7 10, Figure 8
60 for EI and 10 for GoThru; the area-under-curve sweep is 10 (our choice: the paper does not say).

Target: the whole paper in at most 1 hour on 2 cores. The machine may be shared; the load average at start
is printed because other work on it slows every number here.

Usage: python benchmarks/bench_experiments.py [--seeds K] [--cores N] [--quick]
"""

from __future__ import annotations

import argparse
import itertools
import os
import shutil
import subprocess
import sys
import tempfile
import time
from collections import defaultdict
from pathlib import Path

from hydra import compose, initialize_config_dir

from ei_framework.cli.conf_dir import conf_dir
from ei_framework.results_file import read_jsonl

TARGET_S = 3600.0
EXPERIMENTS = ("fig2", "fig3", "fig4", "fig5", "fig6", "fig7", "fig8", "auc")
SAMPLE_ROBOTS = (10, 50, 100)


def ei_run() -> str:
    beside = Path(sys.executable).with_name("ei-run")
    return str(beside) if beside.exists() else (shutil.which("ei-run") or "ei-run")


def sweep(overrides: list[str], where: Path, cores: int) -> float:
    """Run one ei-run sweep into ``where``; its wall seconds."""
    command = [ei_run(), *overrides, f"hydra.sweep.dir={where}", "hydra/launcher=joblib"]
    command.append(f"hydra.launcher.n_jobs={cores}")
    start = time.perf_counter()
    done = subprocess.run(command, cwd=where.parent, capture_output=True, text=True)
    wall = time.perf_counter() - start
    if done.returncode != 0 or list(where.rglob("error.json")):
        sys.exit(f"bench_experiments: sweep {' '.join(overrides)} failed:\n{done.stderr[-3000:]}")
    return wall


def point_key(config) -> tuple:
    """What decides a run's cost apart from the fleet size: learner, action set, method, state, GoThru."""
    method = config["method"]
    return (
        config["learner"]["name"],
        config["actions"]["name"],
        method["name"],
        method.get("duration_ms"),
        tuple(config["state"]),
        bool(config["world"]["gothru"]),
    )


def costs(where: Path) -> dict[tuple, dict[int, float]]:
    """``{point key: {robots: mean loop wall seconds per run}}`` of every record under ``where``."""
    walls: dict[tuple, dict[int, list[float]]] = defaultdict(lambda: defaultdict(list))
    for path in where.rglob("results.jsonl"):
        for record in read_jsonl(path):
            walls[point_key(record["config"])][record["robots"]].append(record["wall_seconds"])
    return {k: {r: sum(v) / len(v) for r, v in sorted(by.items())} for k, by in walls.items()}


def interpolate(curve: dict[int, float], robots: int) -> float:
    xs = sorted(curve)
    if robots <= xs[0]:
        return curve[xs[0]]
    for x0, x1 in itertools.pairwise(xs):
        if robots <= x1:
            return curve[x0] + (curve[x1] - curve[x0]) * (robots - x0) / (x1 - x0)
    return curve[xs[-1]]


def paper_plan() -> dict[str, list[tuple[list[str], tuple, list[int], int]]]:
    """``{experiment: [(job overrides, point key, robot counts, paper seeds)]}`` composed from the configs."""
    plan: dict[str, list[tuple[list[str], tuple, list[int], int]]] = {}
    with initialize_config_dir(config_dir=str(conf_dir()), version_base="1.3"):
        for name in EXPERIMENTS:
            cfg = compose("config", overrides=[f"+experiment={name}"], return_hydra_config=True)
            params = {k: str(v).split(",") for k, v in cfg.hydra.sweeper.params.items()}
            robots = [int(r) for r in params.pop("robots")]
            points: list[list[str]] = [[]]
            for key, values in params.items():
                points = [[*p, f"{key}={v}"] for p in points for v in values]
            plan[name] = []
            for point in points:
                job = compose("config", overrides=[f"+experiment={name}", *point])
                plan[name].append((point, point_key(job), robots, int(job.replications)))
    return plan


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=5, help="seeds per point of the reduced Figure 2")
    parser.add_argument("--cores", type=int, default=2, help="joblib workers")
    parser.add_argument("--quick", action="store_true", help="2 seeds and only robots 10/50/100 in Part A")
    args = parser.parse_args()
    seeds = 2 if args.quick else args.seeds
    load = os.getloadavg()[0]
    tmp = Path(tempfile.mkdtemp(prefix="bench_experiments_"))
    try:
        robots_a = "10,50,100" if args.quick else "10,20,30,40,50,60,70,80,90,100"
        part_a = tmp / "fig2"
        wall_a = sweep(
            ["+experiment=fig2", f"replications={seeds}", f"robots={robots_a}"], part_a, args.cores
        )
        loop_a = sum(r["wall_seconds"] for p in part_a.rglob("results.jsonl") for r in read_jsonl(p))
        runs_a = sum(len(read_jsonl(p)) for p in part_a.rglob("results.jsonl"))
        overhead = wall_a * args.cores / loop_a

        plan = paper_plan()
        fig2_lines = {p[0] for p, _, _, _ in plan["fig2"]}
        others = sorted({p[0] for name in EXPERIMENTS[1:-1] for p, _, _, _ in plan[name]} - fig2_lines)
        sample = ",".join(str(r) for r in SAMPLE_ROBOTS)
        part_b = tmp / "lines"
        lines = ",".join(o.removeprefix("line=") for o in others)
        wall_b = sweep(
            ["+experiment=fig2", f"line={lines}", f"robots={sample}", "replications=1"], part_b, args.cores
        )
        part_c = tmp / "auc"
        wall_c = sweep(["+experiment=auc", f"robots={sample}", "replications=1"], part_c, args.cores)
        measured = {**costs(part_c), **costs(part_b), **costs(part_a)}

        print(f"# bench_experiments: load average {load:.2f} at start, {args.cores} joblib workers\n")
        print("| part | what | runs | wall s |")
        print("| --- | --- | ---: | ---: |")
        print(
            f"| A | reduced Figure 2: 7 lines x robots {robots_a} x {seeds} seeds | {runs_a} | {wall_a:.1f} |"
        )
        print(
            f"| B | other lines of Figures 3-8, 1 seed at robots {sample} "
            f"| {len(others) * len(SAMPLE_ROBOTS)} | {wall_b:.1f} |"
        )
        print(f"| C | area-under-curve methods x durations, 1 seed at robots {sample} | 72 | {wall_c:.1f} |")
        print(f"\noverhead factor (Part A wall x workers / summed loop time): {overhead:.2f}\n")

        print("| experiment | paper runs | estimated wall on this machine |")
        print("| --- | ---: | ---: |")
        total = 0.0
        all_runs = 0
        for name in EXPERIMENTS:
            cpu = 0.0
            runs = 0
            for _, key, robots, paper_seeds in plan[name]:
                cpu += sum(paper_seeds * interpolate(measured[key], r) for r in robots)
                runs += paper_seeds * len(robots)
            wall = overhead * cpu / args.cores
            total += wall
            all_runs += runs
            print(f"| {name} | {runs} | {wall / 60:.1f} min |")
        verdict = "PASS" if total <= TARGET_S else "FAIL"
        print(f"| **whole paper** | {all_runs} | **{total / 60:.1f} min** (target <= 60 min: {verdict}) |")
        scale = f"{seeds} -> 60 seeds" + ("" if not args.quick else ", 3 -> 10 robot counts")
        print(
            f"\nFigure 2 alone, measured {wall_a:.0f} s at {seeds} seeds, scaled linearly ({scale}): "
            f"{wall_a * 60 / seeds * (10 / 3 if args.quick else 1) / 60:.1f} min"
        )
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
