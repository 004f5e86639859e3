"""Render benchmark: ``ei-run render=gif`` of a 600-s, 20-robot run against the same run without pictures.

Each case is one whole ``ei-run`` process timed from outside (Python and Hydra start-up, the simulation,
the frames, writing final.png and run.gif), ``--repeats`` times; the table shows the best and the median.
The baseline (``render=none``) is measured in the same run, so the difference is what the pictures cost.
Target: the GIF run in under 15 s on the 2-core machine. The load average at start is printed because
other work on a shared machine slows every number here.

Usage: python benchmarks/bench_render.py [--repeats N] [--robots N] [--duration S]
"""

from __future__ import annotations

import argparse
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from PIL import Image

TARGET_S = 15.0


def ei_run() -> str:
    beside = Path(sys.executable).with_name("ei-run")
    return str(beside) if beside.exists() else (shutil.which("ei-run") or "ei-run")


def timed(render: str, robots: int, duration: float, where: Path) -> float:
    """Wall seconds of one ``ei-run`` with ``render``; exits if the run fails or its pictures are missing."""
    job = where / render
    command = [
        ei_run(),
        f"render={render}",
        f"robots={robots}",
        f"duration={duration}",
        f"hydra.run.dir={job}",
    ]
    start = time.perf_counter()
    done = subprocess.run(command, cwd=where, capture_output=True, text=True)
    wall = time.perf_counter() - start
    if done.returncode != 0:
        sys.exit(f"bench_render: {' '.join(command)} failed:\n{done.stderr[-3000:]}")
    if render == "gif":
        with Image.open(job / "run.gif") as gif:
            frames = gif.n_frames
        if frames < 2 or not (job / "final.png").is_file():
            sys.exit(f"bench_render: the gif run left {frames} frame(s) and no final.png")
    shutil.rmtree(job)
    return wall


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--robots", type=int, default=20)
    parser.add_argument("--duration", type=float, default=600.0)
    args = parser.parse_args()
    print(f"load average at start: {' '.join(f'{x:.2f}' for x in os.getloadavg())} on {os.cpu_count()} cores")
    with tempfile.TemporaryDirectory() as tmp:
        where = Path(tmp)
        walls: dict[str, list[float]] = {"none": [], "gif": []}
        for _ in range(args.repeats):
            for render in walls:  # interleaved, so that a change in load hits both cases alike
                walls[render].append(timed(render, args.robots, args.duration, where))
    print(
        f"\n{args.robots} robots, {args.duration:g} simulated s, {args.repeats} runs each (whole processes)"
    )
    print("| case | best s | median s |")
    print("| --- | ---: | ---: |")
    for render, values in walls.items():
        print(f"| render={render} | {min(values):.2f} | {statistics.median(values):.2f} |")
    cost = statistics.median(walls["gif"]) - statistics.median(walls["none"])
    verdict = "meets" if statistics.median(walls["gif"]) < TARGET_S else "misses"
    print(f"\npictures cost {cost:.2f} s (medians); the gif run {verdict} the {TARGET_S:g}-s target")


if __name__ == "__main__":
    main()
