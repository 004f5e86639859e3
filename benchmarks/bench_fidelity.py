"""Fidelity benchmark: our simulator beside the Java Alphabet Soup reference, per world and fleet size.

Table 1 runs OUR simulator for every (world, robot count) point and puts its means beside the Java
reference's, read from ``benchmarks/reference/java_simple_world.csv`` (columns world, robots, seed,
delivered_300, delivered_600, words_600, collisions_wall, collisions_robot, collisions_bucket,
collisions_total, conflicts, stuck_evades, pressed_at_end, loop_wall_s). Points the CSV lacks print "-".

* Seeds: by default each point runs the seed numbers the Java table holds for it (seeds 1-200 where the
  spread of a count needs them, 1-10 elsewhere; 1-10 for a point without Java rows), so both sides of a
  row average the same seed numbers and the same number of runs. ``--seeds``/``--first-seed`` instead run
  the one range they give at every point. Each row prints n (ours / Java).

* Worlds: ``original`` (the default world), ``gothru`` (``world.gothru=true``: robots pass through each
  other, reference section 11) and ``gothru_all`` (``world.no_interaction=true``: nothing interacts but the
  walls).
* Every run is composed exactly as ``ei-run`` composes it: the Hydra config in ``conf/`` with the world's
  override, the bench's ``robots/seed/replications/duration/window`` and any ``--override``, turned into
  RunSpecs by ``ei_framework.cli.run_config.specs_from_config``. So ``dt`` (a step in seconds, or whatever
  the config accepts) reaches the run unchanged, and ``--override dt=...`` measures a variant.
* Delivered letters = the record's ``letters_placed``: the count over the whole run (its window twin is
  ``letters_placed_window``), compared with Java's ``delivered_600``. Java counts a letter when its 2-s
  transfer starts, we when it ends: at most one letter per word station (7) apart.
* Conflicts, stuck evades and "pressed against a wall at the end" are not in the record: the bench reads
  the kernel's event log as the run drains it (CONFLICT, BLOCKED and COLLIDED events) and the fleet's
  positions at the end; it cross-checks its event counts against the record.

Table 2 drives one robot with no buckets and nothing else in the world (a bare ``_kernel.Fleet``), from
rest at ``LEG_START`` to a goal due east (+x) at 9, 30, 100 and 150 map units, heading toward the goal or
rotated +90 degrees (north), and reports the time and kernel steps until ARRIVED beside
``benchmarks/reference/java_lone_robot_legs.csv`` (columns distance, heading_case, leg_seconds, steps),
measured the same way: the move is first evaluated when the leg starts, as a move that follows another
step of a task is.

Verdicts (PASS/FAIL; "-" without Java data, and such points are not counted):

* delivered: |ours - Java| <= 10 % of Java, or <= 2 standard errors of the difference,
  sqrt(sd_o^2/n_o + sd_j^2/n_j) (the second test needs >= 2 runs on each side);
* collisions by cause (wall, robot, bucket): the means within 25 % of Java's, or both means below 20
  collisions per run (counts that small are noise, and a ratio of them says nothing). The medians are
  printed beside the means for information: a few robot pairs locked for the rest of a run make a heavy
  tail that moves a mean far more than a median;
* lone-robot legs: leg time within 5 % of Java's.

Conflicts, stuck evades, words and robots pressed at the end are information only.

Usage: nice -n 5 python benchmarks/bench_fidelity.py [--worlds original,gothru] [--robots 10,30,100]
       [--seeds 10] [--first-seed 1] [--jobs 2] [--override dt=reference] [--dt 0.01] [--no-legs]
       (without --seeds and --first-seed: the Java table's seeds per point)
"""

from __future__ import annotations

import argparse
import csv
import math
import os
import statistics
import sys
import time
from collections import defaultdict
from collections.abc import Iterable, Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from pathlib import Path
from typing import Any

# As in bench_sim: OpenBLAS reads this only when numpy loads, and a spinning worker thread would steal one of
# this machine's two cores from the runs.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np
import numpy.typing as npt
from hydra import compose, initialize_config_dir
from omegaconf import OmegaConf

from ei_framework import _kernel
from ei_framework.api import ConfigError
from ei_framework.cli.conf_dir import conf_dir
from ei_framework.cli.run_config import specs_from_config, time_step
from ei_framework.sim.motion import MotionConfig, fleet_params
from ei_framework.sim.run_spec import RunSpec
from ei_framework.sim.simulation import Simulation
from ei_framework.world.config import WorldConfig

WORLDS: dict[str, tuple[str, ...]] = {
    "original": (),
    "gothru": ("world.gothru=true",),
    "gothru_all": ("world.no_interaction=true",),
}
ROBOTS = (5, 10, 20, 30, 40, 60, 80, 100)
REFERENCE_DIR = Path(__file__).resolve().parent / "reference"
JAVA_WORLD_CSV = REFERENCE_DIR / "java_simple_world.csv"
JAVA_LEGS_CSV = REFERENCE_DIR / "java_lone_robot_legs.csv"
JAVA_COLUMNS = (
    "world",
    "robots",
    "seed",
    "delivered_300",
    "delivered_600",
    "words_600",
    "collisions_wall",
    "collisions_robot",
    "collisions_bucket",
    "collisions_total",
    "conflicts",
    "stuck_evades",
    "pressed_at_end",
    "loop_wall_s",
)
LEG_COLUMNS = ("distance", "heading_case", "leg_seconds", "steps")
CAUSES = ("wall", "robot", "bucket")

DELIVERED_TOLERANCE = 0.10  # fraction of Java's mean
DELIVERED_STANDARD_ERRORS = 2.0
COLLISION_TOLERANCE = 0.25  # fraction of Java's mean
TINY_COLLISIONS = 20.0  # per run: both means below this are noise, judged PASS
LEG_TOLERANCE = 0.05  # fraction of Java's leg time
PRESSED_GAP = 0.5  # map units between a robot's disc and the nearest wall
PRESSED_WINDOW_S = 5.0  # a wall collision this close to the end counts as pressing
DEFAULT_SEEDS = range(1, 11)  # a point without Java rows, and the --first-seed/--seeds defaults
# Java's loop seconds come from these seeds only: they are the table's timing measurement, while the
# further seeds of a point were run later for their counts alone, with counters and beside other jobs.
JAVA_TIMED_SEEDS = range(1, 11)

LEG_DISTANCES = (9.0, 30.0, 100.0, 150.0)  # map units
HEADING_CASES = ("toward", "perpendicular")
LEG_START = (25.0, 150.0)  # map units, as in the Java measurement; goals due east, the farthest at x = 175
LEG_TIMEOUT_S = 60.0  # simulated seconds; a leg that has not arrived by then is reported as such

# Keys the bench sets itself for every point; an --override of one of them would silently change the grid.
BENCH_KEYS = ("robots", "seed", "replications", "duration", "window", "world.gothru", "world.no_interaction")


# ---------------------------------------------------------------- our runs


@dataclass(frozen=True)
class RunResult:
    """What table 1 needs from one of our runs: counts over the whole run, loop wall seconds."""

    world: str
    robots: int
    seed: int
    delivered: int
    words: int
    collisions: dict[str, int]  # by cause: wall, robot, bucket
    conflicts: int
    stuck_evades: int
    pressed_at_end: int
    loop_wall_s: float


class EventTally:
    """Counts from the kernel's event log that the run's record does not keep.

    Java reports conflicts and stuck evades apart (our record's ``conflicts`` is their sum), and "pressed
    at the end" needs to know which robots hit a wall in the last ``PRESSED_WINDOW_S`` seconds. The log is
    the only place with per-event times, and the Simulation drains it in chunks; the tally sees each chunk.
    """

    def __init__(self, n_robots: int, wall_since_s: float) -> None:
        self.conflicts = 0
        self.stuck_evades = 0
        self.collisions = np.zeros(4, dtype=np.int64)  # indexed by other_kind (NONE, ROBOT, BUCKET, WALL)
        self.hit_wall_lately = np.zeros(n_robots, dtype=bool)
        self._since = wall_since_s

    def add(self, log: npt.NDArray[np.void]) -> None:
        """Count one drained chunk of the log."""
        kind = log["kind"]
        self.conflicts += int(np.count_nonzero(kind == _kernel.CONFLICT))
        self.stuck_evades += int(np.count_nonzero(kind == _kernel.BLOCKED))
        collided = kind == _kernel.COLLIDED
        other = log["other_kind"].astype(np.intp)
        self.collisions += np.bincount(other[collided], minlength=4)
        lately = collided & (other == _kernel.WALL) & (log["time"] >= self._since)
        self.hit_wall_lately[log["robot"][lately]] = True


def pressed_against_wall(sim: Simulation, hit_wall_lately: npt.NDArray[np.bool_]) -> int:
    """Robots whose disc ends within PRESSED_GAP of a wall and that hit a wall in the last seconds.

    This is how the Java runner counts robots stuck pushing into a wall at the end of a run: a symptom of a
    controller that keeps aiming through the map edge.
    """
    world = sim.spec.world
    positions = np.asarray(sim.fleet.positions)
    radii = np.asarray(sim.fleet.robot_radii)
    x, y = positions[:, 0], positions[:, 1]
    gap = np.minimum.reduce([x - radii, world.map_width - x - radii, y - radii, world.map_height - y - radii])
    return int(np.count_nonzero((gap <= PRESSED_GAP) & hit_wall_lately))


def measure_run(world: str, spec: RunSpec) -> RunResult:
    """Run one spec to its end and collect table 1's numbers (module level, so a process pool can pickle it).

    The tally listens to the log chunks the Simulation drains (its ``log_listener``): the run itself is
    untouched. Its counts must agree with the record's.
    """
    sim = Simulation(spec)
    tally = EventTally(spec.robots, spec.duration_s - PRESSED_WINDOW_S)
    sim.log_listener = tally.add
    summary = sim.run()
    collisions = {cause: int(summary["collisions"][cause]) for cause in CAUSES}
    logged = {
        "wall": int(tally.collisions[_kernel.WALL]),
        "robot": int(tally.collisions[_kernel.ROBOT]),
        "bucket": int(tally.collisions[_kernel.BUCKET]),
    }
    if logged != collisions or tally.conflicts + tally.stuck_evades != summary["conflicts"]:
        raise RuntimeError(
            f"{world}, {spec.robots} robots, seed {spec.seed}: the event log ({logged}, "
            f"{tally.conflicts} conflicts + {tally.stuck_evades} stuck) disagrees with the record "
            f"({collisions}, {summary['conflicts']} decisions): the tally missed a log chunk"
        )
    return RunResult(
        world=world,
        robots=spec.robots,
        seed=spec.seed,
        delivered=int(summary["letters_placed"]),
        words=int(summary["words_completed"]),
        collisions=collisions,
        conflicts=tally.conflicts,
        stuck_evades=tally.stuck_evades,
        pressed_at_end=pressed_against_wall(sim, tally.hit_wall_lately),
        loop_wall_s=float(summary["wall_seconds"]),
    )


def check_overrides(overrides: Sequence[str]) -> None:
    """Refuse an --override of a key the bench sets per point (it would be overwritten or skew the grid)."""
    for override in overrides:
        key = override.split("=", 1)[0].lstrip("+~")
        if key in BENCH_KEYS:
            raise SystemExit(f"bench_fidelity: --override {override}: the bench sets {key} itself")


def composed_config(world: str, overrides: Sequence[str], point: Sequence[str] = ()) -> dict[str, Any]:
    """The resolved config ``ei-run`` would see for the world, the user's overrides and the point's keys."""
    cfg = compose("config", overrides=[*WORLDS[world], *overrides, *point])
    plain = OmegaConf.to_container(cfg, resolve=True)
    assert isinstance(plain, dict)
    return {str(k): v for k, v in plain.items()}


def seed_ranges(seeds: Sequence[int]) -> list[range]:
    """Sorted distinct seeds as runs of consecutive numbers: [1, 2, 3, 7, 8] -> [range(1, 4), range(7, 9)]."""
    ranges: list[range] = []
    for seed in sorted(set(seeds)):
        if ranges and ranges[-1].stop == seed:
            ranges[-1] = range(ranges[-1].start, seed + 1)
        else:
            ranges.append(range(seed, seed + 1))
    return ranges


def point_specs(
    world: str, robots: int, seeds: Sequence[int], duration_s: float, overrides: Sequence[str]
) -> list[RunSpec]:
    """The RunSpecs of one point, one per seed, composed as ``ei-run`` does (one job per run of seeds)."""
    specs: list[RunSpec] = []
    for run in seed_ranges(seeds):
        point = [
            f"robots={robots}",
            f"seed={run.start}",
            f"replications={len(run)}",
            f"duration={duration_s}",
            f"window={duration_s / 2}",
        ]
        specs += specs_from_config(composed_config(world, overrides, point))
    return specs


def run_all(specs: Sequence[tuple[str, RunSpec]], pool: ProcessPoolExecutor | None) -> list[RunResult]:
    """Every (world, spec) run, in order: in this process, or spread over the pool."""
    if pool is None:
        return [measure_run(world, spec) for world, spec in specs]
    return list(pool.map(measure_run, [w for w, _ in specs], [s for _, s in specs]))


# ---------------------------------------------------------------- the Java side


@dataclass(frozen=True)
class Sample:
    """Mean, sample standard deviation (NaN with one value) and size of one quantity over runs."""

    mean: float
    sd: float
    n: int


def sample(values: Iterable[float]) -> Sample:
    """The Sample of some values (at least one)."""
    xs = [float(v) for v in values]
    return Sample(statistics.fmean(xs), statistics.stdev(xs) if len(xs) > 1 else math.nan, len(xs))


JavaPoints = dict[tuple[str, int], dict[str, list[float]]]
"""(world, robots) -> column -> one value per Java run (``seed`` included, as a float like the rest)."""


def csv_rows(path: Path, columns: Sequence[str]) -> list[dict[str, str]]:
    """A reference CSV's rows, checked for the columns the bench reads; an absent file has none."""
    if not path.is_file():
        return []
    with path.open(newline="") as f:
        reader = csv.DictReader(f)
        missing = [c for c in columns if c not in (reader.fieldnames or [])]
        if missing:
            raise SystemExit(f"bench_fidelity: {path} lacks the columns {missing}")
        return list(reader)


def read_java_world(path: Path) -> JavaPoints:
    """Java's runs by point, from the reference CSV; an absent file is no data (Java cells print "-")."""
    points: JavaPoints = {}
    for row in csv_rows(path, JAVA_COLUMNS):
        key = (row["world"].strip(), int(row["robots"]))
        columns = points.setdefault(key, defaultdict(list))
        for column in JAVA_COLUMNS[2:]:
            columns[column].append(float(row[column]))
    return points


def java_seeds(java: JavaPoints, world: str, robots: int) -> list[int]:
    """The seed numbers of the point's Java runs, sorted; DEFAULT_SEEDS for a point without Java rows."""
    theirs = java.get((world, robots))
    if not theirs:
        return list(DEFAULT_SEEDS)
    return sorted({int(s) for s in theirs["seed"]})


def read_java_legs(path: Path) -> dict[tuple[float, str], tuple[float, float]]:
    """(distance, heading case) -> (leg seconds, steps), the mean if the CSV repeats a case."""
    legs: dict[tuple[float, str], list[tuple[float, float]]] = defaultdict(list)
    for row in csv_rows(path, LEG_COLUMNS):
        key = (float(row["distance"]), row["heading_case"].strip())
        legs[key].append((float(row["leg_seconds"]), float(row["steps"])))
    return {
        key: (statistics.fmean(s for s, _ in rows), statistics.fmean(n for _, n in rows))
        for key, rows in legs.items()
    }


# ---------------------------------------------------------------- verdicts


def delivered_verdict(ours: Sample, java: Sample | None) -> str:
    """PASS if within DELIVERED_TOLERANCE of Java, or within 2 standard errors of the difference.

    The relative test alone would fail a small fleet whose seed-to-seed spread exceeds 10 %; the standard
    error test alone would pass anything measured with few seeds or fail large, precisely measured fleets
    for a 2 % bias. Either suffices.
    """
    if java is None:
        return "-"
    difference = abs(ours.mean - java.mean)
    if difference <= DELIVERED_TOLERANCE * java.mean:
        return "PASS"
    standard_error = math.sqrt(ours.sd**2 / ours.n + java.sd**2 / java.n)  # NaN unless both n >= 2
    return "PASS" if difference <= DELIVERED_STANDARD_ERRORS * standard_error else "FAIL"


def collision_verdict(ours_mean: float, java_mean: float | None) -> str:
    """PASS if within COLLISION_TOLERANCE of Java's mean, or if both are below TINY_COLLISIONS per run."""
    if java_mean is None:
        return "-"
    if ours_mean < TINY_COLLISIONS and java_mean < TINY_COLLISIONS:
        return "PASS"
    return "PASS" if abs(ours_mean - java_mean) <= COLLISION_TOLERANCE * java_mean else "FAIL"


def leg_verdict(ours_s: float | None, java_s: float | None) -> str:
    """PASS if our leg time is within LEG_TOLERANCE of Java's; a leg that never arrives fails."""
    if java_s is None:
        return "-"
    if ours_s is None:
        return "FAIL"
    return "PASS" if abs(ours_s - java_s) <= LEG_TOLERANCE * java_s else "FAIL"


# ---------------------------------------------------------------- table 1


def fmt_sample(s: Sample | None) -> str:
    """``mean ± sd (n)``, the sd left out for a single run; "-" for no data."""
    if s is None:
        return "-"
    spread = "" if math.isnan(s.sd) else f" ± {s.sd:.1f}"
    return f"{s.mean:.1f}{spread} (n={s.n})"


def fmt_ratio(ours: float, java: float | None) -> str:
    """The ratio ours / Java to two decimals; "-" without Java data, "n/a" when Java's mean is 0."""
    if java is None:
        return "-"
    return f"{ours / java:.2f}" if java != 0 else "n/a"


def fmt_beside(ours: float, java: float | None) -> str:
    """``ours / Java (ratio)`` of two means, for the columns that need less room than delivered letters."""
    if java is None:
        return f"{ours:.1f} / -"
    return f"{ours:.1f} / {java:.1f} ({fmt_ratio(ours, java)})"


def fmt_medians(ours: float, java: float | None) -> str:
    """``ours / Java`` of two medians (whole or half counts), "-" for Java without data."""

    def count(x: float) -> str:
        return f"{x:.1f}".removesuffix(".0")

    return f"{count(ours)} / {'-' if java is None else count(java)}"


TABLE1_HEADER = (
    "world",
    "robots",
    "n ours / Java",
    "delivered, ours",
    "delivered, Java",
    "ours / Java",
    "delivered",
    "wall coll. ours / Java (ratio)",
    "wall median ours / Java",
    "wall",
    "robot coll. ours / Java (ratio)",
    "robot median ours / Java",
    "robot",
    "bucket coll. ours / Java (ratio)",
    "bucket median ours / Java",
    "bucket",
    "conflicts ours / Java (ratio)",
    "stuck evades ours / Java",
    "pressed at end ours / Java",
    "words ours / Java",
)


def fidelity_rows(results: Sequence[RunResult], java: JavaPoints) -> list[tuple[list[str], list[str]]]:
    """(cells, verdicts) per (world, robots) point of ``results``, in the order the points first appear."""
    by_point: dict[tuple[str, int], list[RunResult]] = defaultdict(list)
    for result in results:
        by_point[(result.world, result.robots)].append(result)
    rows = []
    for (world, robots), runs in by_point.items():
        theirs = java.get((world, robots))

        def java_mean(column: str, theirs: dict[str, list[float]] | None = theirs) -> float | None:
            return statistics.fmean(theirs[column]) if theirs else None

        def java_median(column: str, theirs: dict[str, list[float]] | None = theirs) -> float | None:
            return statistics.median(theirs[column]) if theirs else None

        ours = sample(r.delivered for r in runs)
        java_delivered = sample(theirs["delivered_600"]) if theirs else None
        verdicts = [delivered_verdict(ours, java_delivered)]
        cells = [
            world,
            str(robots),
            f"{len(runs)} / {len(theirs['seed']) if theirs else '-'}",
            fmt_sample(ours),
            fmt_sample(java_delivered),
            fmt_ratio(ours.mean, java_delivered.mean if java_delivered else None),
            verdicts[0],
        ]
        for cause in CAUSES:
            mine = statistics.fmean(r.collisions[cause] for r in runs)
            java_cause = java_mean(f"collisions_{cause}")
            verdicts.append(collision_verdict(mine, java_cause))
            median = statistics.median(r.collisions[cause] for r in runs)
            cells += [
                fmt_beside(mine, java_cause),
                fmt_medians(median, java_median(f"collisions_{cause}")),
                verdicts[-1],
            ]
        cells += [
            fmt_beside(statistics.fmean(r.conflicts for r in runs), java_mean("conflicts")),
            fmt_beside(statistics.fmean(r.stuck_evades for r in runs), java_mean("stuck_evades")),
            fmt_beside(statistics.fmean(r.pressed_at_end for r in runs), java_mean("pressed_at_end")),
            fmt_beside(statistics.fmean(r.words for r in runs), java_mean("words_600")),
        ]
        rows.append((cells, verdicts))
    return rows


def markdown(header: Sequence[str], rows: Iterable[Sequence[str]]) -> list[str]:
    """A markdown table's lines."""
    return ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)] + [
        "| " + " | ".join(row) + " |" for row in rows
    ]


def count_verdicts(verdicts: Iterable[str]) -> tuple[int, int]:
    """(PASS, FAIL) among verdicts; "-" (no Java data) counts as neither."""
    listed = list(verdicts)
    return listed.count("PASS"), listed.count("FAIL")


def fidelity_table(results: Sequence[RunResult], java: JavaPoints) -> tuple[list[str], tuple[int, int]]:
    """Table 1's lines, ending with its PASS/FAIL count line, and the (PASS, FAIL) counts."""
    rows = fidelity_rows(results, java)
    passed, failed = count_verdicts(v for _, vs in rows for v in vs)
    without = sum(1 for _, vs in rows if vs[0] == "-")
    lines = markdown(TABLE1_HEADER, (cells for cells, _ in rows))
    lines.append("")
    lines.append(
        f"Table 1: PASS {passed}, FAIL {failed} (delivered and collisions by cause, 4 verdicts per point; "
        f"{len(rows) - without} points with Java data, {without} without)."
    )
    return lines, (passed, failed)


# ---------------------------------------------------------------- table 2: lone-robot legs


@dataclass(frozen=True)
class Leg:
    """One lone-robot leg: simulated seconds and kernel steps from the move_to until ARRIVED."""

    seconds: float
    steps: int


def lone_robot_leg(
    world: WorldConfig, motion: MotionConfig, dt: Any, distance: float, heading_case: str, seed: int
) -> Leg | None:
    """Drive one robot from rest at LEG_START to a goal ``distance`` units east; None if it never arrives.

    A bare fleet with one robot and no buckets isolates the move controller (aiming, acceleration,
    braking, arrival) from everything else. The robot evades as the original method does if it is ever
    blocked, which a lone robot should not be. ``dt`` goes to fleet_params as given (None: reference steps).

    A command given between steps acts at the robot's next act, a step later; within a task the next
    move acts at once when the previous step ends. So the leg starts from a zero-length move: its arrival
    is the end of a task step, and the leg's move is given in answer to it, as the executor does. The leg
    time and steps are counted from there.
    """
    params = fleet_params(world, motion, dt=dt, seed=seed)
    fleet = _kernel.Fleet(
        params,
        _kernel.Discs(np.array([LEG_START], dtype=np.float64), np.array([world.robot_radius])),
        _kernel.Discs(np.zeros((0, 2)), np.zeros(0)),
    )
    fleet.set_heading(0, 0.0 if heading_case == "toward" else math.pi / 2)
    commit = params.conflict_commit
    fleet.set_reflex(-1, _kernel.CONFLICT, _kernel.Reflex(_kernel.REFLEX_EVADE, commit))
    fleet.set_reflex(-1, _kernel.BLOCKED, _kernel.Reflex(_kernel.REFLEX_EVADE, 0.0))
    fleet.move_to(0, *LEG_START)
    started = fleet.advance(LEG_TIMEOUT_S)
    if started is None or started[2] != _kernel.ARRIVED:
        return None
    start_time, start_steps = started[0], int(fleet.steps_taken)
    fleet.move_to(0, LEG_START[0] + distance, LEG_START[1])
    while (event := fleet.advance(LEG_TIMEOUT_S)) is not None:
        if event[2] == _kernel.ARRIVED:
            return Leg(event[0] - start_time, int(fleet.steps_taken) - start_steps)
    return None


LEGS_HEADER = (
    "distance",
    "heading",
    "leg s, ours",
    "steps, ours",
    "leg s, Java",
    "steps, Java",
    "leg s ours / Java",
    "steps ours / Java",
    "PASS/FAIL",
)


def legs_table(
    legs: dict[tuple[float, str], Leg | None], java: dict[tuple[float, str], tuple[float, float]]
) -> tuple[list[str], tuple[int, int]]:
    """Table 2's lines, ending with its PASS/FAIL count line, and the (PASS, FAIL) counts."""
    rows, verdicts = [], []
    for (distance, case), leg in legs.items():
        theirs = java.get((distance, case))
        java_s, java_steps = theirs if theirs else (None, None)
        verdicts.append(leg_verdict(leg.seconds if leg else None, java_s))
        rows.append(
            [
                f"{distance:g}",
                case,
                f"{leg.seconds:.3f}" if leg else "no arrival",
                str(leg.steps) if leg else "-",
                "-" if java_s is None else f"{java_s:.3f}",
                "-" if java_steps is None else f"{java_steps:g}",
                fmt_ratio(leg.seconds, java_s) if leg else "-",
                fmt_ratio(leg.steps, java_steps) if leg else "-",
                verdicts[-1],
            ]
        )
    passed, failed = count_verdicts(verdicts)
    lines = markdown(LEGS_HEADER, rows)
    lines.append("")
    lines.append(f"Table 2: PASS {passed}, FAIL {failed} (leg time within {LEG_TOLERANCE:.0%} of Java's).")
    return lines, (passed, failed)


def measure_legs(
    world: WorldConfig, motion: MotionConfig, dt: Any, seed: int
) -> dict[tuple[float, str], Leg | None]:
    """Every (distance, heading case) leg."""
    return {
        (d, case): lone_robot_leg(world, motion, dt, d, case, seed)
        for d in LEG_DISTANCES
        for case in HEADING_CASES
    }


# ---------------------------------------------------------------- wall time


def wall_table(results: Sequence[RunResult], elapsed: dict[str, float], java: JavaPoints) -> list[str]:
    """Per world: our runs' loop seconds and the bench's elapsed time, beside Java's loop seconds.

    Java's mean is over the points we ran only, so the two means describe the same fleet sizes, and over
    its JAVA_TIMED_SEEDS runs only, the ones measured for their time.
    """
    rows = []
    for world, seconds in elapsed.items():
        mine = [r for r in results if r.world == world]
        points = {r.robots for r in mine}
        theirs = [
            s
            for (w, n), cols in java.items()
            if w == world and n in points
            for seed, s in zip(cols["seed"], cols["loop_wall_s"], strict=True)
            if int(seed) in JAVA_TIMED_SEEDS
        ]
        ours_mean = statistics.fmean(r.loop_wall_s for r in mine)
        java_mean = statistics.fmean(theirs) if theirs else None
        rows.append(
            [
                world,
                str(len(mine)),
                f"{sum(r.loop_wall_s for r in mine):.1f}",
                f"{ours_mean:.3f}",
                str(len(theirs)) if theirs else "-",
                "-" if java_mean is None else f"{java_mean:.3f}",
                fmt_ratio(ours_mean, java_mean),
                f"{seconds:.1f}",
            ]
        )
    header = (
        "world",
        "our runs",
        "our loop wall s, total",
        "our loop wall s / run",
        "Java runs",
        "Java loop wall s / run",
        "ours / Java (per run)",
        "bench elapsed s",
    )
    return markdown(header, rows)


# ---------------------------------------------------------------- main


def int_list(text: str) -> list[int]:
    """``10,30,100`` -> [10, 30, 100]."""
    return [int(x) for x in text.split(",") if x.strip()]


def dt_value(text: str) -> float | str:
    """A step in seconds, or ``reference`` (the reference's time advance), as the ``dt`` key takes it."""
    try:
        return float(text)
    except ValueError:
        return text


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--worlds", default=",".join(WORLDS), help=f"comma list of {', '.join(WORLDS)}")
    parser.add_argument("--robots", type=int_list, default=list(ROBOTS), help="comma list of fleet sizes")
    parser.add_argument(
        "--seeds",
        type=int,
        help=f"runs per point, the same at every point (default: the Java table's seeds of each point; "
        f"with --first-seed alone, {len(DEFAULT_SEEDS)})",
    )
    parser.add_argument(
        "--first-seed", type=int, help=f"seeds first-seed .. +seeds-1 (default {DEFAULT_SEEDS.start})"
    )
    parser.add_argument("--duration", type=float, default=600.0, help="simulated s per run (Java's: 600)")
    parser.add_argument("--jobs", type=int, default=2, help="worker processes (default 2; 1 = in process)")
    parser.add_argument(
        "--override", action="append", default=[], help="an ei-run config override, e.g. dt=reference"
    )
    parser.add_argument("--dt", type=dt_value, help="lone-robot legs' dt (default: the composed config's dt)")
    parser.add_argument("--no-legs", action="store_true", help="skip table 2")
    parser.add_argument("--java-csv", type=Path, default=JAVA_WORLD_CSV)
    parser.add_argument("--java-legs-csv", type=Path, default=JAVA_LEGS_CSV)
    args = parser.parse_args(argv)
    worlds = [w for w in args.worlds.split(",") if w]
    unknown = [w for w in worlds if w not in WORLDS]
    if unknown:
        parser.error(f"unknown worlds {unknown}; allowed: {', '.join(WORLDS)}")
    if (args.seeds is not None and args.seeds < 1) or args.jobs < 1 or not args.robots:
        parser.error("--seeds and --jobs must be >= 1 and --robots non-empty")
    if args.first_seed is not None and args.first_seed < 0:
        parser.error("--first-seed must be >= 0")
    check_overrides(args.override)
    java = read_java_world(args.java_csv)
    same_seeds: list[int] | None = None  # None: each point runs its Java seeds
    if args.seeds is not None or args.first_seed is not None:
        first = DEFAULT_SEEDS.start if args.first_seed is None else args.first_seed
        same_seeds = list(range(first, first + (len(DEFAULT_SEEDS) if args.seeds is None else args.seeds)))

    started = time.perf_counter()
    load_before = os.getloadavg()[0]
    # Compose every spec before simulating anything, so a bad override fails at once, as ei-run does.
    try:
        with initialize_config_dir(config_dir=str(conf_dir()), version_base="1.3"):
            specs = {
                w: [
                    (w, s)
                    for n in args.robots
                    for s in point_specs(
                        w, n, same_seeds or java_seeds(java, w, n), args.duration, args.override
                    )
                ]
                for w in worlds
            }
            base = composed_config("original", args.override)
        leg_spec = specs_from_config(base)[0]
    except ConfigError as error:
        print(f"bench_fidelity: configuration error: {error}", file=sys.stderr)
        return 2

    results: list[RunResult] = []
    elapsed: dict[str, float] = {}
    pool = ProcessPoolExecutor(max_workers=args.jobs) if args.jobs > 1 else None
    try:
        for world in worlds:
            world_started = time.perf_counter()
            results += run_all(specs[world], pool)
            elapsed[world] = time.perf_counter() - world_started
            print(f"  {world} done ({elapsed[world]:.0f} s)", file=sys.stderr)
    finally:
        if pool is not None:
            pool.shutdown()

    if same_seeds is None:
        seeds = "the Java table's seeds of each point (n per row; 1-10 without Java rows)"
    else:
        seeds = f"seeds {same_seeds[0]}..{same_seeds[-1]} at every point"
    overrides = " ".join(args.override) or "none"
    print(
        f"Fidelity benchmark: ours beside the Java reference, {args.duration:g} s runs, {seeds}, "
        f"dt = {base['dt']!r} (as composed), overrides: {overrides}."
    )
    if not java:
        print(f"No Java data ({args.java_csv} not found): every Java column is empty.")
    if args.duration != 600.0:
        print(f"Note: Java's columns are 600-s runs; ours here are {args.duration:g} s.")
    print()
    lines, (passed, failed) = fidelity_table(results, java)
    print("\n".join(lines))
    print()
    print(
        "Delivered = letters placed over the whole run (ours: record key letters_placed; Java: "
        f"delivered_600), mean ± sd (n runs). PASS if |ours - Java| <= {DELIVERED_TOLERANCE:.0%} of Java or "
        f"<= {DELIVERED_STANDARD_ERRORS:g} standard errors of the difference. Collisions by cause: per-run "
        f"means, PASS if within {COLLISION_TOLERANCE:.0%} of Java, or if both are below {TINY_COLLISIONS:g} "
        "per run (tiny counts on both sides count as PASS); their medians are information. Conflicts "
        "(forward-cone conflicts, not stuck evades), stuck evades, words and robots pressed at the end (disc "
        f"within {PRESSED_GAP:g} of a wall and a wall collision in the last {PRESSED_WINDOW_S:g} s) are "
        "information only. '-' = no Java data."
    )

    if not args.no_legs:
        dt = time_step(args.dt if args.dt is not None else base["dt"], leg_spec.world)
        print()
        print(
            f"Lone-robot legs: one robot, no buckets, from rest at {LEG_START} to a goal due east; "
            f"dt = {'reference' if dt is None else dt!r}; heading toward the goal or rotated +90 degrees "
            "(north)."
        )
        print()
        leg_seed = DEFAULT_SEEDS.start if args.first_seed is None else args.first_seed
        legs = measure_legs(leg_spec.world, leg_spec.motion, dt, leg_seed)
        leg_lines, (leg_passed, leg_failed) = legs_table(legs, read_java_legs(args.java_legs_csv))
        print("\n".join(leg_lines))
        passed, failed = passed + leg_passed, failed + leg_failed

    print()
    print("Wall time per world (loop = the record's wall_seconds, the simulation loop alone):")
    print()
    print("\n".join(wall_table(results, elapsed, java)))
    print()
    print(
        f"Benchmark wall time {time.perf_counter() - started:.0f} s, {args.jobs} job(s); 1-minute load "
        f"average {load_before:.2f} at start, {os.getloadavg()[0]:.2f} at end ({os.cpu_count()} CPUs)."
    )
    print(f"PASS {passed}, FAIL {failed} (both tables; '-' verdicts not counted).")
    return 0


if __name__ == "__main__":
    sys.exit(main())
