"""Kernel benchmark: all-pairs neighbour query against scipy's cKDTree, and fleet step time.

Prints one markdown table. Every scene is at the reference density (20 robots and 68 buckets per
200 x 300 map units); larger fleets get a larger map with the same 2:3 aspect.

Part A times ``_kernel.pairs_within`` (surface gap <= 4, radii 3-5; making its ``Discs`` included) against
``cKDTree(centres).query_pairs(gap + 2 * max_radius)`` followed by the exact surface-gap filter (tree build
included; scipy's result is not sorted, ours is, and sorting is left out of scipy's time), and against a
chunked numpy brute force where that is feasible. All answers are compared in the same run.

Part B times ``Fleet.advance`` under a busy workload: every robot has a random move_to goal, conflicts and
blocked robots evade by kernel reflexes, and each ARRIVED stops the stepper so that a new goal is issued.
The time per step is the wall time of the advance loop divided by the steps taken.

Part B side by side (``--baseline-python P --baseline-script S``): the fleet step only, timed ``--rounds``
times in turn in this install and in another one (``P``, an interpreter with, say, the previous main
installed, and ``S``, that version's own copy of this script, whose ``bench_fleet`` builds the same scene
from the same seed through its own API). Each round is a fresh process per side; the table gives per fleet
size both sides' fastest and median ms per step and their ratios, so a claim of "no slower" rests on the
same scenes measured alternately in one run, not on numbers from different sessions.

Usage: python benchmarks/bench_kernel.py [--quick] [--seed N]
       python benchmarks/bench_kernel.py --baseline-python P --baseline-script S [--rounds 5] [--quick]
"""

import argparse
import json
import math
import os
import statistics
import subprocess
import sys
import time

# ei_framework sets this too, but isort puts numpy first, and OpenBLAS reads it only when numpy loads: without
# it here an OpenBLAS worker thread spins beside the timed runs (this machine has two cores).
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np
from scipy.spatial import cKDTree

from ei_framework import _kernel as k

REFERENCE_AREA = 200.0 * 300.0  # map units^2 holding 20 robots and 68 buckets
ROBOTS_PER_MAP = 20
BUCKETS_PER_MAP = 68
GAP = 4.0  # surface gap of the neighbour query, map units
RADIUS = 4.0

# Targets: (part, N) -> (description, predicate on the row)
PAIR_TARGET_SPEEDUP = 5.0
STEP_TARGETS_MS = {1000: 0.5, 10000: 5.0}


def map_for(robots: int) -> tuple[float, float]:
    """Width and height (2:3) of the map holding `robots` at the reference density."""
    area = REFERENCE_AREA * robots / ROBOTS_PER_MAP
    width = math.sqrt(area * 2.0 / 3.0)
    return width, 1.5 * width


def median_time(fn, budget_s: float, min_reps: int = 3, max_reps: int = 5000) -> tuple[float, object]:
    """Median wall time (s) of fn() over enough repetitions to fill about budget_s; also its last result."""
    start = time.perf_counter()
    result = fn()
    first = time.perf_counter() - start
    reps = int(min(max_reps, max(min_reps, budget_s / max(first, 1e-9))))
    times = []
    for _ in range(reps):
        start = time.perf_counter()
        result = fn()
        times.append(time.perf_counter() - start)
    return statistics.median(times), result


def place_apart(rng, count, width, height, radius, spacing, batch=4096):
    """Random centres with pairwise distance > spacing: rejection sampling against a cell grid."""
    cell = spacing
    columns, rows = int(width / cell) + 1, int(height / cell) + 1
    owner = np.full((rows, columns), -1, dtype=np.int64)  # cell size = spacing: at most one centre per cell
    out = np.empty((count, 2))
    placed = 0
    while placed < count:
        candidates = rng.uniform((radius, radius), (width - radius, height - radius), (batch, 2))
        for p in candidates:
            cx, cy = int(p[0] / cell), int(p[1] / cell)
            if owner[cy, cx] >= 0:
                continue
            clear = True
            for ny in range(max(cy - 1, 0), min(cy + 2, rows)):
                for nx in range(max(cx - 1, 0), min(cx + 2, columns)):
                    j = owner[ny, nx]
                    if j >= 0 and (out[j, 0] - p[0]) ** 2 + (out[j, 1] - p[1]) ** 2 <= spacing * spacing:
                        clear = False
                        break
                if not clear:
                    break
            if clear:
                out[placed] = p
                owner[cy, cx] = placed
                placed += 1
                if placed == count:
                    break
    return out


# ------------------------------------------------------------------ part A: neighbour query


def scipy_pairs(centres, radii, gap):
    pairs = cKDTree(centres).query_pairs(r=gap + 2.0 * radii.max(), output_type="ndarray")
    d = centres[pairs[:, 0]] - centres[pairs[:, 1]]
    surface = np.sqrt(d[:, 0] ** 2 + d[:, 1] ** 2) - radii[pairs[:, 0]] - radii[pairs[:, 1]]
    return pairs[surface <= gap]


def brute_pairs(centres, radii, gap, chunk=1024):
    found = []
    for start in range(0, len(centres), chunk):
        block = slice(start, start + chunk)
        d = centres[block, None, :] - centres[None, :, :]
        surface = np.sqrt(d[..., 0] ** 2 + d[..., 1] ** 2) - radii[block, None] - radii[None, :]
        i, j = np.nonzero(surface <= gap)
        i += start
        keep = i < j
        found.append(np.stack([i[keep], j[keep]], axis=1))
    return np.concatenate(found)


def sorted_pairs(pairs):
    pairs = np.asarray(pairs, dtype=np.int64)
    lo, hi = np.minimum(pairs[:, 0], pairs[:, 1]), np.maximum(pairs[:, 0], pairs[:, 1])
    order = np.lexsort((hi, lo))
    return np.stack([lo[order], hi[order]], axis=1)


def bench_pairs(n, rng, budget_s, brute_limit):
    width, height = map_for(n)
    centres = rng.uniform((0.0, 0.0), (width, height), (n, 2))
    radii = rng.uniform(3.0, 5.0, n)
    area = k.MapRect(width, height)
    ours_s, ours = median_time(lambda: k.pairs_within(k.Discs(centres, radii), area, GAP), budget_s)
    scipy_s, theirs = median_time(lambda: scipy_pairs(centres, radii, GAP), budget_s)
    same = np.array_equal(sorted_pairs(ours), sorted_pairs(theirs)) and np.array_equal(
        ours, sorted_pairs(ours)
    )
    brute_s = None
    if n <= brute_limit:
        brute_s, brute = median_time(lambda: brute_pairs(centres, radii, GAP), budget_s, min_reps=1)
        same = same and np.array_equal(sorted_pairs(brute), sorted_pairs(ours))
    ratio = scipy_s / ours_s
    target = result = "—"
    if n in (1000, 10000):
        target = f"≥ {PAIR_TARGET_SPEEDUP:g}x cKDTree"
        result = "PASS" if ratio >= PAIR_TARGET_SPEEDUP and same else "FAIL"
    if not same:
        result = "FAIL (answers differ)"
    return {
        "benchmark": f"A pairs_within, gap {GAP:g} ({len(ours)} pairs)",
        "n": n,
        "map": f"{width:.0f} x {height:.0f}",
        "ours": f"{ours_s * 1e3:.4f}",
        "ckdtree": f"{scipy_s * 1e3:.4f}",
        "numpy": f"{brute_s * 1e3:.3f}" if brute_s is not None else "—",
        "ratio": f"{ratio:.1f}x",
        "same": "yes" if same else "NO",
        "target": target,
        "result": result,
    }


# ------------------------------------------------------------------ part B: fleet step


def busy_fleet(n, rng):
    width, height = map_for(n)
    m = round(n * BUCKETS_PER_MAP / ROBOTS_PER_MAP)
    robots = place_apart(rng, n, width, height, RADIUS, 2.0 * RADIUS + 0.5)
    buckets = place_apart(rng, m, width, height, RADIUS, 2.0 * RADIUS + 0.5)
    params = k.FleetParams()
    params.width, params.height = width, height
    params.seed = int(rng.integers(1 << 31))
    params.stop_mask = (1 << k.ARRIVED) | (1 << k.COMMAND_DONE)
    fleet = k.Fleet(params, k.Discs(robots, np.full(n, RADIUS)), k.Discs(buckets, np.full(m, RADIUS)))
    fleet.set_reflex(-1, k.CONFLICT, k.Reflex(k.REFLEX_EVADE, 0.25))
    fleet.set_reflex(-1, k.BLOCKED, k.Reflex(k.REFLEX_EVADE, 0.0))

    # Goals within about a reference map's reach, so a trip lasts seconds at any fleet size.
    def new_goal(robot):
        x, y = fleet.positions[robot] + rng.uniform(-100.0, 100.0, 2)
        fleet.move_to(robot, min(max(x, RADIUS), width - RADIUS), min(max(y, RADIUS), height - RADIUS))

    for robot in range(n):
        new_goal(robot)
    return fleet, new_goal, m


def run_fleet(fleet, new_goal, seconds):
    """Advances `seconds` of simulated time, re-issuing goals; returns (wall s, steps, events)."""
    until = fleet.time + seconds
    steps0 = fleet.steps_taken
    events = 0
    start = time.perf_counter()
    while (event := fleet.advance(until)) is not None:
        events += 1
        new_goal(event[1])
    wall = time.perf_counter() - start
    return wall, fleet.steps_taken - steps0, events


def bench_fleet(n, rng, sim_seconds):
    fleet, new_goal, m = busy_fleet(n, rng)
    run_fleet(fleet, new_goal, 1.0)  # warm-up: everyone sets off
    fleet.drain_log()
    wall, steps, arrivals = run_fleet(fleet, new_goal, sim_seconds)
    log = fleet.drain_log()
    conflicts = int(np.count_nonzero(log["kind"] == k.CONFLICT))
    ms = wall / steps * 1e3
    target = result = "—"
    if n in STEP_TARGETS_MS:
        target = f"≤ {STEP_TARGETS_MS[n]:g} ms/step"
        result = "PASS" if ms <= STEP_TARGETS_MS[n] else "FAIL"
    width, height = map_for(n)
    return {
        "benchmark": f"B fleet step, {m} buckets ({arrivals} arrivals, {conflicts} conflicts, {steps} steps)",
        "n": n,
        "map": f"{width:.0f} x {height:.0f}",
        "ours": f"{ms:.4f}",
        "ckdtree": "—",
        "numpy": "—",
        "ratio": "—",
        "same": "—",
        "target": target,
        "result": result,
    }


COLUMNS = [
    ("benchmark", "benchmark"),
    ("n", "N"),
    ("map", "map"),
    ("ours", "ours (ms)"),
    ("ckdtree", "cKDTree (ms)"),
    ("numpy", "numpy brute (ms)"),
    ("ratio", "cKDTree / ours"),
    ("same", "same answer"),
    ("target", "target"),
    ("result", "result"),
]


def print_table(rows):
    print("| " + " | ".join(title for _, title in COLUMNS) + " |")
    print("|" + "|".join("---" for _ in COLUMNS) + "|")
    for row in rows:
        print("| " + " | ".join(str(row[key]) for key, _ in COLUMNS) + " |")


# Runs in either interpreter: imports the given copy of this script and times part B only, one scene per
# size from its own seeded generator, printing {size: ms per step} as JSON.
FLEET_WORKER = r"""
import importlib.util, json, sys
spec = importlib.util.spec_from_file_location("bench_kernel_copy", sys.argv[1])
bench = importlib.util.module_from_spec(spec)
spec.loader.exec_module(bench)
import numpy as np
seed, sizes = int(sys.argv[2]), json.loads(sys.argv[3])
out = {}
for n, seconds in sizes:
    row = bench.bench_fleet(int(n), np.random.default_rng(seed), float(seconds))
    out[str(n)] = float(row["ours"])
print(json.dumps(out))
"""


def fleet_round(python: str, script: str, seed: int, sizes: dict[int, float]) -> dict[int, float]:
    """One fresh process of ``python`` timing ``script``'s part B: ms per step by fleet size."""
    done = subprocess.run(
        [python, "-c", FLEET_WORKER, script, str(seed), json.dumps(list(sizes.items()))],
        capture_output=True,
        text=True,
        cwd="/",  # never import a source tree from the working directory instead of the install
        env={**os.environ, "OPENBLAS_NUM_THREADS": "1"},
    )
    if done.returncode != 0:
        sys.exit(f"bench_kernel: {python} {script} failed:\n{done.stderr[-3000:]}")
    return {int(n): ms for n, ms in json.loads(done.stdout.strip().splitlines()[-1]).items()}


def compare_fleet(args, sizes: dict[int, float]) -> int:
    """Part B in this install and the baseline's, alternately, ``--rounds`` times: print the table."""
    ours_script = os.path.abspath(__file__)
    ours: dict[int, list[float]] = {n: [] for n in sizes}
    base: dict[int, list[float]] = {n: [] for n in sizes}
    for r in range(args.rounds):
        # Alternate which side goes first, so a slow spell at the start of a round hits both alike.
        order = [(sys.executable, ours_script, ours), (args.baseline_python, args.baseline_script, base)]
        for python, script, into in order if r % 2 == 0 else order[::-1]:
            for n, ms in fleet_round(python, script, args.seed, sizes).items():
                into[n].append(ms)
        print(f"  round {r + 1}/{args.rounds} done", file=sys.stderr)
    load = os.getloadavg()
    print(
        f"Part B, fleet step (ms per step), this install ({sys.executable}) against the baseline "
        f"({args.baseline_python}, {args.baseline_script}), {args.rounds} alternating rounds, seed "
        f"{args.seed}; load average {load[0]:.2f} {load[1]:.2f} {load[2]:.2f}."
    )
    print()
    columns = ["N", "ours fastest", "base fastest", "ours / base (fastest)", "ours median", "base median"]
    print("| " + " | ".join([*columns, "ours / base (median)"]) + " |")
    print("|---|---|---|---|---|---|---|")
    for n in sizes:
        of, bf = min(ours[n]), min(base[n])
        om, bm = statistics.median(ours[n]), statistics.median(base[n])
        print(f"| {n} | {of:.4f} | {bf:.4f} | {of / bf:.3f} | {om:.4f} | {bm:.4f} | {om / bm:.3f} |")
    return 0


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="smaller sizes and shorter timings (smoke run)")
    parser.add_argument("--seed", type=int, default=1, help="seed of the random scenes")
    parser.add_argument("--baseline-python", help="interpreter of another install: part B side by side")
    parser.add_argument(
        "--baseline-script", help="that version's own bench_kernel.py (its API builds the scene)"
    )
    parser.add_argument("--rounds", type=int, default=5, help="alternating rounds per side (with a baseline)")
    args = parser.parse_args(argv)
    rng = np.random.default_rng(args.seed)
    if args.quick:
        pair_sizes, budget, brute_limit = [20, 100, 1000, 10000], 0.05, 1000
        fleet_sizes = {20: 2.0, 100: 1.0, 1000: 0.5}
    else:
        pair_sizes, budget, brute_limit = [20, 100, 1000, 10000, 100000], 0.8, 10000
        fleet_sizes = {20: 30.0, 100: 20.0, 1000: 10.0, 10000: 4.0}
    if (args.baseline_python is None) != (args.baseline_script is None):
        parser.error("--baseline-python and --baseline-script go together")
    if args.rounds < 1:
        parser.error(f"--rounds must be >= 1, got {args.rounds}")
    if args.baseline_python is not None:
        return compare_fleet(args, fleet_sizes)
    rows = [bench_pairs(n, rng, budget, brute_limit) for n in pair_sizes]
    rows += [bench_fleet(n, rng, seconds) for n, seconds in fleet_sizes.items()]
    print(
        f"Reference density ({ROBOTS_PER_MAP} robots, {BUCKETS_PER_MAP} buckets per 200 x 300); "
        f"part A times are medians per query, part B per step; numpy {np.__version__}."
    )
    print()
    print_table(rows)
    return 0 if all(not row["result"].startswith("FAIL") for row in rows) else 1


if __name__ == "__main__":
    sys.exit(main())
