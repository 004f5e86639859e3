"""Fidelity benchmark: our simulator beside the Java Alphabet Soup reference, per world and fleet size.

Two worlds of the reference, each with its own Java table (``--world simple|greedy|both``, default both):

* the simple world (the default ``ei-run`` world; ``docs/world.md``, "Measured beside the Java reference"):
  table 1, beside ``benchmarks/reference/java_simple_world.csv`` (columns world, robots, seed,
  delivered_300, delivered_600, words_600, collisions_wall, collisions_robot, collisions_bucket,
  collisions_total, conflicts, stuck_evades, pressed_at_end, loop_wall_s), and table 2 (lone-robot legs);
* the greedy world (``world=greedy``: 400-s warm-up, then the measured run; ``docs/greedy-world.md``,
  "How it maps onto ei_framework"): table 3, beside ``benchmarks/reference/java_greedy_world.csv`` (columns
  world, robots, seed, delivered_letters, completed_words, letters_in_completed_words, bundles_filled,
  collisions_wall, collisions_robot, collisions_bucket, collisions_total, conflicts, stuck_evades,
  loop_wall_s; every count over the measured 600 s after Java's 400-s warm-up and statistics reset).

Tables 1 and 3 run OUR simulator for every (world, robot count) point and put its means beside the Java
reference's. Points the CSV lacks print "-".

* Seeds: by default each point runs the seed numbers the Java table holds for it (seeds 1-200 where the
  spread of a count needs them, 1-10 elsewhere; 1-10 for a point without Java rows), so both sides of a
  row average the same seed numbers and the same number of runs. ``--seeds``/``--first-seed`` instead run
  the one range they give at every point. Each row prints n (ours / Java).

* Interaction variants, in each world (``--worlds``): ``original``, ``gothru`` (``world.gothru=true``:
  robots pass through each other, reference section 11) and ``gothru_all`` (``world.no_interaction=true``:
  nothing interacts but the walls). The Java CSVs name them so in their ``world`` column.
* Every run is composed exactly as ``ei-run`` composes it: the Hydra config in ``conf/`` with the world's
  overrides (``world=greedy`` for the greedy world, then the variant's), the bench's
  ``robots/seed/replications/duration/window`` and any ``--override``, turned into RunSpecs by
  ``ei_framework.cli.run_config.specs_from_config``. So ``dt`` and the greedy world's ``warmup`` reach the
  run as composed, and ``--override dt=...`` (or ``method.commit_s=...``) measures a variant.
* Delivered letters = the record's ``letters_placed``: letters whose bucket-to-word transfer started after
  the warm-up (none in the simple world, so the whole run), as both Java runners count them; compared with
  ``delivered_600`` (simple) or ``delivered_letters`` (greedy). Completed letters (greedy table) = the
  record's ``letters_in_completed_words``, the letters of the words finished after the warm-up, compared
  with Java's column of that name; completed words = the record's ``words_completed``, beside Java's
  ``words_600`` or ``completed_words``.
* Conflicts, stuck evades and "pressed against a wall at the end" are not in the record: the bench reads
  the kernel's event log as the run drains it (CONFLICT events are Java's ``conflicts``, evades started by
  the conflict test; BLOCKED events its ``stuck_evades``, by the stuck rule; COLLIDED events by cause) and
  the fleet's positions at the end; it cross-checks its event counts against the record.

Table 2 drives one robot with no buckets and nothing else in the world (a bare ``_kernel.Fleet``), from
rest at ``LEG_START`` to a goal due east (+x) at 9, 30, 100 and 150 map units, heading toward the goal or
rotated +90 degrees (north), and reports the time and kernel steps until ARRIVED beside
``benchmarks/reference/java_lone_robot_legs.csv`` (columns distance, heading_case, leg_seconds, steps),
measured the same way: the move is first evaluated when the leg starts, as a move that follows another
step of a task is.

Verdicts (PASS/FAIL; "-" without Java data, and such points are not counted), the same rules in both worlds:

* delivered (and, in the greedy world, completed letters): |ours - Java| <= 10 % of Java, or <= 2 standard
  errors of the difference, sqrt(sd_o^2/n_o + sd_j^2/n_j) (the second test needs >= 2 runs on each side);
* collisions by cause (wall, robot, bucket): the means within 25 % of Java's, or both means below 20
  collisions per run (counts that small are noise, and a ratio of them says nothing). The medians are
  printed beside the means for information: a few robot pairs locked for the rest of a run make a heavy
  tail that moves a mean far more than a median;
* lone-robot legs: leg time within 5 % of Java's.

Conflicts, stuck evades, words and robots pressed at the end are information only.

Usage: nice -n 5 python benchmarks/bench_fidelity.py [--world simple|greedy|both] [--worlds original,gothru]
       [--robots 10,30,100] [--seeds 10] [--first-seed 1] [--jobs 2] [--override dt=reference] [--dt 0.01]
       [--no-legs]   (without --seeds and --first-seed: the Java table's seeds per point)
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
from collections.abc import Callable, Iterable, Sequence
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
from ei_framework.sim.motion import MotionConfig, conflict_commit, fleet_params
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
JAVA_GREEDY_CSV = REFERENCE_DIR / "java_greedy_world.csv"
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
JAVA_GREEDY_COLUMNS = (
    "world",
    "robots",
    "seed",
    "delivered_letters",
    "completed_words",
    "letters_in_completed_words",
    "bundles_filled",
    "collisions_wall",
    "collisions_robot",
    "collisions_bucket",
    "collisions_total",
    "conflicts",
    "stuck_evades",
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
BENCH_KEYS = (
    "world",
    "robots",
    "seed",
    "replications",
    "duration",
    "window",
    "world.gothru",
    "world.no_interaction",
)


# ---------------------------------------------------------------- our runs


@dataclass(frozen=True)
class RunResult:
    """What tables 1 and 3 need from one of our runs: counts after the warm-up, loop wall seconds."""

    world: str  # the interaction variant: a key of WORLDS, as the Java CSVs' world column names it
    robots: int
    seed: int
    delivered: int
    words: int
    collisions: dict[str, int]  # by cause: wall, robot, bucket
    conflicts: int
    stuck_evades: int
    pressed_at_end: int
    loop_wall_s: float
    completed_letters: int = 0  # letters of the words completed after the warm-up
    family: str = "simple"  # which world: a key of FAMILIES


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

    def forget(self) -> None:
        """Start the counts again, as the record does at the end of a warm-up."""
        self.conflicts = self.stuck_evades = 0
        self.collisions[:] = 0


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


def measure_run(family: str, world: str, spec: RunSpec) -> RunResult:
    """Run one spec to its end and collect its table's numbers (module level, for the process pool).

    The tally listens to the log chunks the Simulation drains (its ``log_listener``): the run itself is
    untouched. The chunk drained when the clock reaches the warm-up's end holds everything up to it, so the
    tally starts again after that chunk, as the record's counters do. Its counts must agree with the record's.
    """
    sim = Simulation(spec)
    tally = EventTally(spec.robots, spec.end_s - PRESSED_WINDOW_S)
    warming_up = spec.warmup_s > 0.0

    def tally_and_restart(log: npt.NDArray[np.void]) -> None:
        nonlocal warming_up
        tally.add(log)
        if warming_up and sim.fleet.time >= spec.warmup_s:
            tally.forget()
            warming_up = False

    sim.log_listener = tally_and_restart
    summary = sim.run()
    collisions = {cause: int(summary["collisions"][cause]) for cause in CAUSES}
    logged = {
        "wall": int(tally.collisions[_kernel.WALL]),
        "robot": int(tally.collisions[_kernel.ROBOT]),
        "bucket": int(tally.collisions[_kernel.BUCKET]),
    }
    if logged != collisions or tally.conflicts + tally.stuck_evades != summary["conflicts"]:
        raise RuntimeError(
            f"{family} {world}, {spec.robots} robots, seed {spec.seed}: the event log ({logged}, "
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
        completed_letters=int(summary["letters_in_completed_words"]),
        family=family,
    )


def check_overrides(overrides: Sequence[str]) -> None:
    """Refuse an --override of a key the bench sets per point (it would be overwritten or skew the grid)."""
    for override in overrides:
        key = override.split("=", 1)[0].lstrip("+~")
        if key in BENCH_KEYS:
            raise SystemExit(f"bench_fidelity: --override {override}: the bench sets {key} itself")


def composed_config(
    world: str, overrides: Sequence[str], point: Sequence[str] = (), family: str = "simple"
) -> dict[str, Any]:
    """The resolved config ``ei-run`` would see for the world, the user's overrides and the point's keys."""
    cfg = compose("config", overrides=[*FAMILIES[family].overrides, *WORLDS[world], *overrides, *point])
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
    world: str,
    robots: int,
    seeds: Sequence[int],
    duration_s: float,
    overrides: Sequence[str],
    family: str = "simple",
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
        specs += specs_from_config(composed_config(world, overrides, point, family))
    return specs


def run_all(specs: Sequence[tuple[str, str, RunSpec]], pool: ProcessPoolExecutor | None) -> list[RunResult]:
    """Every (family, world, spec) run, in order: in this process, or spread over the pool."""
    if pool is None or not specs:
        return [measure_run(*run) for run in specs]
    return list(pool.map(measure_run, *zip(*specs, strict=True)))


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


def read_java_world(path: Path, columns_read: Sequence[str] = JAVA_COLUMNS) -> JavaPoints:
    """Java's runs by point, from a reference CSV with ``columns_read`` (world and robots first).

    An absent file is no data (Java cells print "-").
    """
    points: JavaPoints = {}
    for row in csv_rows(path, columns_read):
        key = (row["world"].strip(), int(row["robots"]))
        columns = points.setdefault(key, defaultdict(list))
        for column in columns_read[2:]:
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


# ---------------------------------------------------------------- tables 1 and 3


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


LETTERS = "letters"  # mean ± sd both sides, ratio, delivered_verdict
COLLISIONS = "collisions"  # means with ratio, medians, collision_verdict
INFO = "info"  # means with ratio, no verdict


@dataclass(frozen=True)
class Quantity:
    """One compared quantity of a fidelity table: our value of a run, Java's CSV column and the rule."""

    name: str
    ours: Callable[[RunResult], float]
    java_column: str
    rule: str  # LETTERS, COLLISIONS or INFO

    def header(self) -> tuple[str, ...]:
        """The quantity's column headings."""
        if self.rule == LETTERS:
            return (f"{self.name}, ours", f"{self.name}, Java", "ours / Java", self.name)
        if self.rule == COLLISIONS:
            return (f"{self.name} coll. ours / Java (ratio)", f"{self.name} median ours / Java", self.name)
        return (self.name,)

    def cells(self, runs: Sequence[RunResult], java: list[float] | None) -> tuple[list[str], str | None]:
        """The quantity's cells at one point, and its verdict (None for information)."""
        mine = [self.ours(r) for r in runs]
        if self.rule == LETTERS:
            ours, theirs = sample(mine), sample(java) if java is not None else None
            verdict = delivered_verdict(ours, theirs)
            ratio = fmt_ratio(ours.mean, theirs.mean if theirs else None)
            return [fmt_sample(ours), fmt_sample(theirs), ratio, verdict], verdict
        java_mean = statistics.fmean(java) if java is not None else None
        beside = fmt_beside(statistics.fmean(mine), java_mean)
        if self.rule == COLLISIONS:
            verdict = collision_verdict(statistics.fmean(mine), java_mean)
            medians = fmt_medians(
                statistics.median(mine), statistics.median(java) if java is not None else None
            )
            return [beside, medians, verdict], verdict
        return [beside], None


def by_cause(cause: str) -> Quantity:
    """Collisions of one cause (wall, robot, bucket), judged by collision_verdict."""
    return Quantity(cause, lambda r: r.collisions[cause], f"collisions_{cause}", COLLISIONS)


@dataclass(frozen=True)
class Family:
    """A world of the reference and its Java table: how ei-run selects it and what its table compares."""

    overrides: tuple[str, ...]  # before the variant's (WORLDS) and the user's
    java_csv: Path
    java_columns: tuple[str, ...]
    quantities: tuple[Quantity, ...]
    table: str  # the table's name in the count line
    judged: str  # what its verdicts judge, for the count line

    @property
    def verdicts_per_point(self) -> int:
        """How many of the quantities are judged."""
        return sum(q.rule != INFO for q in self.quantities)


FAMILIES: dict[str, Family] = {
    "simple": Family(
        (),
        JAVA_WORLD_CSV,
        JAVA_COLUMNS,
        (
            Quantity("delivered", lambda r: r.delivered, "delivered_600", LETTERS),
            *(by_cause(c) for c in CAUSES),
            Quantity("conflicts ours / Java (ratio)", lambda r: r.conflicts, "conflicts", INFO),
            Quantity("stuck evades ours / Java", lambda r: r.stuck_evades, "stuck_evades", INFO),
            Quantity("pressed at end ours / Java", lambda r: r.pressed_at_end, "pressed_at_end", INFO),
            Quantity("words ours / Java", lambda r: r.words, "words_600", INFO),
        ),
        "Table 1",
        "delivered and collisions by cause",
    ),
    "greedy": Family(
        ("world=greedy",),
        JAVA_GREEDY_CSV,
        JAVA_GREEDY_COLUMNS,
        (
            Quantity("delivered", lambda r: r.delivered, "delivered_letters", LETTERS),
            Quantity(
                "completed letters", lambda r: r.completed_letters, "letters_in_completed_words", LETTERS
            ),
            *(by_cause(c) for c in CAUSES),
            Quantity("conflicts ours / Java (ratio)", lambda r: r.conflicts, "conflicts", INFO),
            Quantity("stuck evades ours / Java", lambda r: r.stuck_evades, "stuck_evades", INFO),
            Quantity("completed words ours / Java", lambda r: r.words, "completed_words", INFO),
        ),
        "Table 3",
        "delivered, completed letters and collisions by cause",
    ),
}
"""The worlds the bench measures, by the name ``--world`` takes."""


def world_label(family: str, world: str) -> str:
    """A row's world: the variant alone in the simple (default) world, prefixed in the greedy one."""
    return world if family == "simple" else f"{family} {world}"


def table_header(family: str = "simple") -> tuple[str, ...]:
    """The column headings of a family's table."""
    quantities = FAMILIES[family].quantities
    return ("world", "robots", "n ours / Java", *(h for q in quantities for h in q.header()))


def fidelity_rows(
    results: Sequence[RunResult], java: JavaPoints, family: str = "simple"
) -> list[tuple[list[str], list[str]]]:
    """(cells, verdicts) per (world, robots) point of the family's ``results``, in the order they appear."""
    by_point: dict[tuple[str, int], list[RunResult]] = defaultdict(list)
    for result in results:
        if result.family == family:
            by_point[(result.world, result.robots)].append(result)
    rows = []
    for (world, robots), runs in by_point.items():
        theirs = java.get((world, robots))
        cells = [
            world_label(family, world),
            str(robots),
            f"{len(runs)} / {len(theirs['seed']) if theirs else '-'}",
        ]
        verdicts = []
        for quantity in FAMILIES[family].quantities:
            column = theirs[quantity.java_column] if theirs else None
            quantity_cells, verdict = quantity.cells(runs, column)
            cells += quantity_cells
            if verdict is not None:
                verdicts.append(verdict)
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


def fidelity_table(
    results: Sequence[RunResult], java: JavaPoints, family: str = "simple"
) -> tuple[list[str], tuple[int, int]]:
    """A family's table (1 or 3), ending with its PASS/FAIL count line, and the (PASS, FAIL) counts."""
    rows = fidelity_rows(results, java, family)
    passed, failed = count_verdicts(v for _, vs in rows for v in vs)
    without = sum(1 for _, vs in rows if vs[0] == "-")
    lines = markdown(table_header(family), (cells for cells, _ in rows))
    lines.append("")
    spec = FAMILIES[family]
    lines.append(
        f"{spec.table}: PASS {passed}, FAIL {failed} ({spec.judged}, {spec.verdicts_per_point} verdicts per "
        f"point; {len(rows) - without} points with Java data, {without} without)."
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


def wall_table(
    results: Sequence[RunResult], elapsed: dict[tuple[str, str], float], java: dict[str, JavaPoints]
) -> list[str]:
    """Per (family, world): our runs' loop seconds and the bench's elapsed time, beside Java's loop seconds.

    Java's mean is over the points we ran only, so the two means describe the same fleet sizes, and over
    its JAVA_TIMED_SEEDS runs only, the ones measured for their time.
    """
    rows = []
    for (family, world), seconds in elapsed.items():
        mine = [r for r in results if (r.family, r.world) == (family, world)]
        points = {r.robots for r in mine}
        theirs = [
            s
            for (w, n), cols in java.get(family, {}).items()
            if w == world and n in points
            for seed, s in zip(cols["seed"], cols["loop_wall_s"], strict=True)
            if int(seed) in JAVA_TIMED_SEEDS
        ]
        ours_mean = statistics.fmean(r.loop_wall_s for r in mine)
        java_mean = statistics.fmean(theirs) if theirs else None
        rows.append(
            [
                world_label(family, world),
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


TABLE_NOTES = {
    "simple": (
        "Delivered = letters placed over the whole run (ours: record key letters_placed; Java: "
        f"delivered_600), mean ± sd (n runs). PASS if |ours - Java| <= {DELIVERED_TOLERANCE:.0%} of Java or "
        f"<= {DELIVERED_STANDARD_ERRORS:g} standard errors of the difference. Collisions by cause: per-run "
        f"means, PASS if within {COLLISION_TOLERANCE:.0%} of Java, or if both are below {TINY_COLLISIONS:g} "
        "per run (tiny counts on both sides count as PASS); their medians are information. Conflicts "
        "(forward-cone conflicts, not stuck evades), stuck evades, words and robots pressed at the end (disc "
        f"within {PRESSED_GAP:g} of a wall and a wall collision in the last {PRESSED_WINDOW_S:g} s) are "
        "information only. '-' = no Java data."
    ),
    "greedy": (
        "Every count is over the measured run after the warm-up. Delivered = letters whose bucket-to-word "
        "transfer started (ours: letters_placed; Java: delivered_letters); completed letters = the letters "
        "of the words completed (ours: letters_in_completed_words; Java: the same column); both mean ± sd "
        "(n runs), judged as delivered is in table 1. Collisions by cause as in table 1 (Java: "
        "collisions_wall/robot/bucket). Conflicts (evades by the conflict test; Java: conflicts), stuck "
        "evades (Java: stuck_evades) and completed words (ours: words_completed; Java: completed_words) are "
        "information only. '-' = no Java data."
    ),
}
"""What each table's columns are, printed under it."""


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument(
        "--world",
        choices=(*FAMILIES, "both"),
        default="both",
        help="the simple world (tables 1 and 2), the greedy world (table 3) or both (default)",
    )
    parser.add_argument(
        "--worlds", default=",".join(WORLDS), help=f"comma list of variants: {', '.join(WORLDS)}"
    )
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
    parser.add_argument(
        "--duration", type=float, default=600.0, help="measured simulated s per run (Java's: 600)"
    )
    parser.add_argument("--jobs", type=int, default=2, help="worker processes (default 2; 1 = in process)")
    parser.add_argument(
        "--override", action="append", default=[], help="an ei-run config override, e.g. dt=reference"
    )
    parser.add_argument("--dt", type=dt_value, help="lone-robot legs' dt (default: the composed config's dt)")
    parser.add_argument("--no-legs", action="store_true", help="skip table 2")
    parser.add_argument("--java-csv", type=Path, default=JAVA_WORLD_CSV, help="the simple world's Java table")
    parser.add_argument(
        "--java-greedy-csv", type=Path, default=JAVA_GREEDY_CSV, help="the greedy world's Java table"
    )
    parser.add_argument("--java-legs-csv", type=Path, default=JAVA_LEGS_CSV)
    args = parser.parse_args(argv)
    families = list(FAMILIES) if args.world == "both" else [args.world]
    worlds = [w for w in args.worlds.split(",") if w]
    unknown = [w for w in worlds if w not in WORLDS]
    if unknown:
        parser.error(f"unknown worlds {unknown}; allowed: {', '.join(WORLDS)}")
    if (args.seeds is not None and args.seeds < 1) or args.jobs < 1 or not args.robots:
        parser.error("--seeds and --jobs must be >= 1 and --robots non-empty")
    if args.first_seed is not None and args.first_seed < 0:
        parser.error("--first-seed must be >= 0")
    check_overrides(args.override)
    csv_paths = {"simple": args.java_csv, "greedy": args.java_greedy_csv}
    java = {f: read_java_world(csv_paths[f], FAMILIES[f].java_columns) for f in families}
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
                (f, w): [
                    (f, w, s)
                    for n in args.robots
                    for s in point_specs(
                        w, n, same_seeds or java_seeds(java[f], w, n), args.duration, args.override, f
                    )
                ]
                for f in families
                for w in worlds
            }
            bases = {f: composed_config("original", args.override, family=f) for f in families}
        base_specs = {f: specs_from_config(base)[0] for f, base in bases.items()}
    except ConfigError as error:
        print(f"bench_fidelity: configuration error: {error}", file=sys.stderr)
        return 2

    results: list[RunResult] = []
    elapsed: dict[tuple[str, str], float] = {}
    pool = ProcessPoolExecutor(max_workers=args.jobs) if args.jobs > 1 else None
    try:
        for key, point in specs.items():
            world_started = time.perf_counter()
            results += run_all(point, pool)
            elapsed[key] = time.perf_counter() - world_started
            print(f"  {world_label(*key)} done ({elapsed[key]:.0f} s)", file=sys.stderr)
    finally:
        if pool is not None:
            pool.shutdown()

    if same_seeds is None:
        seeds = "the Java table's seeds of each point (n per row; 1-10 without Java rows)"
    else:
        seeds = f"seeds {same_seeds[0]}..{same_seeds[-1]} at every point"
    overrides = " ".join(args.override) or "none"
    print(
        f"Fidelity benchmark: ours beside the Java reference, {args.duration:g} s measured per run, {seeds}, "
        f"overrides: {overrides}."
    )
    if args.duration != 600.0:
        print(f"Note: Java's columns are 600-s runs; ours here are {args.duration:g} s.")
    passed = failed = 0
    for family in families:
        base, spec = bases[family], base_specs[family]
        print()
        selected = " ".join(FAMILIES[family].overrides) or "the default world"
        method = spec.method.name
        if method == "original":
            commit = getattr(spec.method.params, "commit_s", None)
            commit = conflict_commit(spec.world, spec.motion) if commit is None else commit
            method += f", conflict commitment {commit:.4g} s"
        print(
            f"{FAMILIES[family].table}, the {family} world ({selected}): dt = {base['dt']!r}, warm-up "
            f"{spec.warmup_s:g} s, method {method} (as composed)."
        )
        if not java[family]:
            print(f"No Java data ({csv_paths[family]} not found): every Java column is empty.")
        print()
        lines, counts = fidelity_table(results, java[family], family)
        print("\n".join(lines))
        passed, failed = passed + counts[0], failed + counts[1]
        print()
        print(TABLE_NOTES[family])
        if family == "simple" and not args.no_legs:
            dt = time_step(args.dt if args.dt is not None else base["dt"], spec.world)
            print()
            print(
                f"Lone-robot legs: one robot, no buckets, from rest at {LEG_START} to a goal due east; "
                f"dt = {'reference' if dt is None else dt!r}; heading toward the goal or rotated +90 degrees "
                "(north)."
            )
            print()
            leg_seed = DEFAULT_SEEDS.start if args.first_seed is None else args.first_seed
            legs = measure_legs(spec.world, spec.motion, dt, leg_seed)
            leg_lines, (leg_passed, leg_failed) = legs_table(legs, read_java_legs(args.java_legs_csv))
            print("\n".join(leg_lines))
            passed, failed = passed + leg_passed, failed + leg_failed

    print()
    warmup = "; in the greedy world ours includes the warm-up, Java's loop_wall_s does not"
    print(
        "Wall time per world (loop = the record's wall_seconds, the simulation loop alone"
        f"{warmup if 'greedy' in families else ''}):"
    )
    print()
    print("\n".join(wall_table(results, elapsed, java)))
    print()
    print(
        f"Benchmark wall time {time.perf_counter() - started:.0f} s, {args.jobs} job(s); 1-minute load "
        f"average {load_before:.2f} at start, {os.getloadavg()[0]:.2f} at end ({os.cpu_count()} CPUs)."
    )
    print(f"PASS {passed}, FAIL {failed} (every table; '-' verdicts not counted).")
    return 0


if __name__ == "__main__":
    sys.exit(main())
