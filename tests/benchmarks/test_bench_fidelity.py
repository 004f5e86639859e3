"""benchmarks/bench_fidelity.py: its verdicts on hand-computed cases, its tables, and a tiny grid end to end.

The Java numbers here come from ``fixtures/FAKE_*.csv``: invented for these tests, not measurements. The real
ones belong in ``benchmarks/reference/``.
"""

from __future__ import annotations

import importlib.util
import math
import sys
from pathlib import Path

import pytest
from hydra import initialize_config_dir

from ei_framework.cli.conf_dir import conf_dir

FIXTURES = Path(__file__).resolve().parent / "fixtures"
FAKE_WORLD_CSV = FIXTURES / "FAKE_java_simple_world.csv"
FAKE_LEGS_CSV = FIXTURES / "FAKE_java_lone_robot_legs.csv"
FAKE_GREEDY_CSV = FIXTURES / "FAKE_java_greedy_world.csv"
BENCH = Path(__file__).resolve().parents[2] / "benchmarks" / "bench_fidelity.py"


def _load_bench():
    spec = importlib.util.spec_from_file_location("bench_fidelity", BENCH)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules["bench_fidelity"] = module  # dataclasses look their module up while the class is built
    spec.loader.exec_module(module)
    return module


bench = _load_bench()


def _result(world, robots, seed, delivered, wall, robot, bucket, **fields):
    other = {"words": 0, "conflicts": 0, "stuck_evades": 0, "pressed_at_end": 0, "loop_wall_s": 0.1}
    return bench.RunResult(
        world=world,
        robots=robots,
        seed=seed,
        delivered=delivered,
        collisions={"wall": wall, "robot": robot, "bucket": bucket},
        **(other | fields),
    )


def test_delivered_verdict_hand_computed():
    S = bench.Sample
    # 100 +- 10 vs 112 +- 10, n = 10 each: 12 apart is 10.7 % of 112 (over 10 %, i.e. 11.2), and
    # 2 SE = 2 sqrt(100/10 + 100/10) = 8.94 < 12: FAIL.
    assert bench.delivered_verdict(S(100, 10, 10), S(112, 10, 10)) == "FAIL"
    # The same means with sd 20: 2 SE = 2 sqrt(400/10 + 400/10) = 17.9 >= 12: PASS on the standard error.
    assert bench.delivered_verdict(S(100, 20, 10), S(112, 20, 10)) == "PASS"
    # 102 vs 112 without spread: 10 apart is 8.9 % of 112: PASS on the 10 % rule.
    assert bench.delivered_verdict(S(102, 0, 10), S(112, 0, 10)) == "PASS"
    # One run a side has no standard error, so only the 10 % rule can pass it: 10.7 % off fails.
    assert bench.delivered_verdict(S(100, math.nan, 1), S(112, math.nan, 1)) == "FAIL"
    assert bench.delivered_verdict(S(100, 10, 10), None) == "-"


def test_collision_verdict_hand_computed():
    assert bench.collision_verdict(120, 100) == "PASS"  # 20 % off
    assert bench.collision_verdict(130, 100) == "FAIL"  # 30 % off
    assert bench.collision_verdict(5, 15) == "PASS"  # both below 20 per run: tiny counts
    assert bench.collision_verdict(19.9, 0) == "PASS"
    assert bench.collision_verdict(25, 10) == "FAIL"  # ours is not tiny, and 150 % off
    assert bench.collision_verdict(30, 0) == "FAIL"
    assert bench.collision_verdict(30, None) == "-"


def test_leg_verdict_hand_computed():
    assert bench.leg_verdict(1.04, 1.0) == "PASS"
    assert bench.leg_verdict(0.94, 1.0) == "FAIL"
    assert bench.leg_verdict(None, 1.0) == "FAIL"  # never arrived
    assert bench.leg_verdict(1.0, None) == "-"


def test_table_against_the_fake_fixture():
    java = bench.read_java_world(FAKE_WORLD_CSV)
    assert sorted(java) == [("original", 5), ("original", 10)]
    results = [
        _result("original", 5, 1, delivered=90, wall=15, robot=160, bucket=230),
        _result("original", 5, 2, delivered=96, wall=17, robot=170, bucket=250),
        _result("gothru", 5, 1, delivered=50, wall=1, robot=0, bucket=9),
    ]
    lines, counts = bench.fidelity_table(results, java)
    original, gothru = lines[2].split(" | "), lines[3].split(" | ")
    assert original[2] == "2 / 2"  # runs, ours / Java
    # Delivered: ours 93 +- 4.24, Java (100, 120) 110 +- 14.14. 17 apart is 15 % of 110, but
    # 2 SE = 2 sqrt(18/2 + 200/2) = 20.9 >= 17: PASS.
    assert original[3:7] == ["93.0 ± 4.2 (n=2)", "110.0 ± 14.1 (n=2)", "0.85", "PASS"]
    # Wall 16 vs 11: 45 % off, but both below 20 per run: PASS. Robot 165 vs 120: 37.5 % off: FAIL.
    # Bucket 240 vs 200: 20 % off: PASS. The medians of two runs are their means.
    assert original[7:16] == [
        "16.0 / 11.0 (1.45)",
        "16 / 11",
        "PASS",
        "165.0 / 120.0 (1.38)",
        "165 / 120",
        "FAIL",
        "240.0 / 200.0 (1.20)",
        "240 / 200",
        "PASS",
    ]
    assert original[16:20] == [
        "0.0 / 310.0 (0.00)",
        "0.0 / 4.0 (0.00)",
        "0.0 / 0.5 (0.00)",
        "0.0 / 0.0 (n/a) |",
    ]
    # No Java rows for GoThru: its Java cells and verdicts are "-" and count neither way.
    assert gothru[2] == "1 / -"
    assert gothru[4:7] == ["-", "-", "-"]
    assert gothru[7:10] == ["1.0 / -", "1 / -", "-"]
    assert counts == (3, 1)
    assert lines[-1].startswith("Table 1: PASS 3, FAIL 1")
    assert "1 points with Java data, 1 without" in lines[-1]


def test_legs_table_against_the_fake_fixture():
    java = bench.read_java_legs(FAKE_LEGS_CSV)
    assert java[(30.0, "toward")] == (2.0, 40.0)
    assert java[(30.0, "perpendicular")] == pytest.approx((2.1, 42.0))  # the mean of a repeated case
    legs = {
        (30.0, "toward"): bench.Leg(2.08, 125),  # 4 % over 2.0: PASS
        (30.0, "perpendicular"): bench.Leg(2.3, 138),  # 9.5 % over 2.1: FAIL
        (9.0, "toward"): bench.Leg(0.6, 36),  # no Java row: "-"
        (9.0, "perpendicular"): None,  # no arrival and no Java row: "-"
    }
    lines, counts = bench.legs_table(legs, java)
    assert counts == (1, 1)
    assert lines[2].split(" | ")[-1] == "PASS |"
    assert lines[3].split(" | ")[-1] == "FAIL |"
    assert "no arrival" in lines[5]


def test_medians_beside_means_on_a_heavy_tail():
    """Three runs with one locked pair: the mean follows the tail, the median does not."""
    java = bench.read_java_world(FAKE_WORLD_CSV)
    results = [
        _result("original", 5, s, delivered=110, wall=0, robot=robot, bucket=200)
        for s, robot in ((1, 100), (2, 110), (3, 2000))
    ]
    cells, verdicts = bench.fidelity_rows(results, java)[0]
    # Robot: mean 736.7 against Java's 120 (FAIL, the verdict reads the mean); medians 110 and 120.
    assert cells[10:13] == ["736.7 / 120.0 (6.14)", "110 / 120", "FAIL"]
    assert verdicts[2] == "FAIL"


def test_each_point_runs_the_java_tables_seeds():
    java = bench.read_java_world(FAKE_WORLD_CSV)
    assert bench.java_seeds(java, "original", 5) == [1, 2]
    assert bench.java_seeds(java, "original", 10) == [1]
    assert bench.java_seeds(java, "gothru", 5) == list(range(1, 11))  # no Java rows: the default seeds
    assert bench.seed_ranges([8, 1, 2, 3, 7, 2]) == [range(1, 4), range(7, 9)]
    with initialize_config_dir(config_dir=str(conf_dir()), version_base="1.3"):
        specs = bench.point_specs("original", 5, [1, 2, 3, 7, 8], 60.0, [])
    assert [s.seed for s in specs] == [1, 2, 3, 7, 8]


def test_java_loop_seconds_from_the_timed_seeds_only():
    java = {("original", 5): {"seed": [1.0, 10.0, 11.0], "loop_wall_s": [1.0, 3.0, 50.0]}}
    results = [_result("original", 5, 1, delivered=1, wall=0, robot=0, bucket=0)]
    row = bench.wall_table(results, {("simple", "original"): 1.0}, {"simple": java})[2].split(" | ")
    assert row[4:6] == ["2", "2.000"]  # seeds 1 and 10; seed 11's 50 s is left out


def test_lone_robot_legs_arrive_in_whole_steps():
    with initialize_config_dir(config_dir=str(conf_dir()), version_base="1.3"):
        spec = bench.specs_from_config(bench.composed_config("original", []))[0]
    dt = 1.0 / 60.0
    for case in bench.HEADING_CASES:
        leg = bench.lone_robot_leg(spec.world, spec.motion, dt, 30.0, case, seed=1)
        assert leg is not None
        assert leg.seconds == pytest.approx(leg.steps * dt)
        # Reference steps are at least 1/60 s each.
        leg = bench.lone_robot_leg(spec.world, spec.motion, None, 30.0, case, seed=1)
        assert leg is not None and leg.seconds >= leg.steps * dt * (1 - 1e-9)


def test_composed_runs_take_the_configs_dt_and_overrides():
    with initialize_config_dir(config_dir=str(conf_dir()), version_base="1.3"):
        default = bench.point_specs("gothru", 5, [1, 2], 60.0, [])
        varied = bench.point_specs("gothru_all", 5, [1, 2], 60.0, ["dt=0.01"])
    assert [s.seed for s in default] == [1, 2]
    assert default[0].dt_s is None and default[0].record["dt"] == "reference"
    assert default[0].world.gothru and not default[0].world.no_interaction
    assert varied[0].dt_s == 0.01 and varied[0].world.no_interaction
    with pytest.raises(SystemExit):
        bench.check_overrides(["robots=3"])


def test_tiny_grid_end_to_end(capsys):
    """2 seeds, 5 robots, 60 s in the simple world's three variants, against the fake fixtures, in process."""
    argv = ["--world", "simple", "--robots", "5", "--seeds", "2", "--duration", "60", "--jobs", "1"]
    argv += ["--java-csv", str(FAKE_WORLD_CSV), "--java-legs-csv", str(FAKE_LEGS_CSV)]
    assert bench.main(argv) == 0
    out = capsys.readouterr().out
    rows = [line for line in out.splitlines() if line.startswith(("| original", "| gothru"))]
    assert [r.split(" | ")[:2] for r in rows] == [
        ["| original", "5"],
        ["| gothru", "5"],
        ["| gothru_all", "5"],
        ["| original", "2"],  # the wall-time table: runs per world
        ["| gothru", "2"],
        ["| gothru_all", "2"],
    ]
    assert "(n=2)" in rows[0]
    robots_and_buckets = rows[2].split(" | ")[10:16]
    # GoThruAll: nothing but walls collides
    assert robots_and_buckets == ["0.0 / -", "0 / -", "-", "0.0 / -", "0 / -", "-"]
    assert out.rstrip().splitlines()[-1].startswith("PASS ")


def test_the_greedy_table_against_the_fake_fixture():
    java = bench.read_java_world(FAKE_GREEDY_CSV, bench.JAVA_GREEDY_COLUMNS)
    assert sorted(java) == [("gothru", 5), ("original", 5)]
    results = [
        _result("original", 5, 1, 190, 45, 110, 30, completed_letters=20, words=3, family="greedy"),
        _result("original", 5, 2, 200, 55, 130, 34, completed_letters=60, words=7, family="greedy"),
        _result("gothru_all", 5, 1, 230, 50, 0, 0, completed_letters=44, family="greedy"),
        _result("original", 5, 1, 1, 0, 0, 0),  # the simple world's: not in the greedy table
    ]
    lines, counts = bench.fidelity_table(results, java, "greedy")
    assert len(lines) == 2 + 2 + 2  # header, rule, two points, blank, count line
    original, no_interaction = lines[2].split(" | "), lines[3].split(" | ")
    assert original[:3] == ["| greedy original", "5", "2 / 2"]
    # Delivered: 195 +- 7.07 against 210 +- 14.14: 15 apart is 7.1 % of 210: PASS.
    assert original[3:7] == ["195.0 ± 7.1 (n=2)", "210.0 ± 14.1 (n=2)", "0.93", "PASS"]
    # Completed letters: 40 +- 28.3 against 40 +- 14.1: equal means: PASS.
    assert original[7:11] == ["40.0 ± 28.3 (n=2)", "40.0 ± 14.1 (n=2)", "1.00", "PASS"]
    # Wall 50 against 50: PASS; robot 120 against 120: PASS; bucket 32 against 11: 191 % off: FAIL.
    assert original[11:20] == [
        "50.0 / 50.0 (1.00)",
        "50 / 50",
        "PASS",
        "120.0 / 120.0 (1.00)",
        "120 / 120",
        "PASS",
        "32.0 / 11.0 (2.91)",
        "32 / 11",
        "FAIL",
    ]
    # Conflicts, stuck evades and completed words are information: ours are 0, 0 and 5.
    assert original[20:] == ["0.0 / 85.0 (0.00)", "0.0 / 2.0 (0.00)", "5.0 / 5.0 (1.00) |"]
    assert no_interaction[2] == "1 / -" and no_interaction[3:7] == ["230.0 (n=1)", "-", "-", "-"]
    assert counts == (4, 1)
    assert lines[-1].startswith(
        "Table 3: PASS 4, FAIL 1 (delivered, completed letters and collisions by cause"
    )
    assert "5 verdicts per point; 1 points with Java data, 1 without" in lines[-1]


def test_greedy_points_are_composed_as_ei_run_world_greedy():
    with initialize_config_dir(config_dir=str(conf_dir()), version_base="1.3"):
        original = bench.point_specs("original", 5, [1, 2], 60.0, [], family="greedy")
        gothru = bench.point_specs("gothru", 5, [3], 60.0, ["warmup=10"], family="greedy")
    assert [s.seed for s in original] == [1, 2]
    assert original[0].world.layout == "waypoints" and original[0].allocator.name == "greedy_reference"
    assert original[0].warmup_s == 400.0 and original[0].duration_s == 60.0 and original[0].window_s == 30.0
    assert not original[0].world.gothru
    assert gothru[0].world.gothru and gothru[0].world.layout == "waypoints" and gothru[0].warmup_s == 10.0
    with pytest.raises(SystemExit, match="the bench sets world itself"):
        bench.check_overrides(["world=greedy"])


def test_tiny_greedy_grid_end_to_end(capsys):
    """1 seed, 5 robots, a 20-s warm-up and 40 measured s, original and GoThru, against the fake fixture.

    measure_run raises if its event tally, started again at the warm-up's end, disagrees with the record.
    """
    argv = ["--world", "greedy", "--worlds", "original,gothru", "--robots", "5", "--seeds", "1"]
    argv += [
        "--duration",
        "40",
        "--jobs",
        "1",
        "--override",
        "warmup=20",
        "--java-greedy-csv",
        str(FAKE_GREEDY_CSV),
    ]
    assert bench.main(argv) == 0
    out = capsys.readouterr().out
    assert "warm-up 20 s" in out and "conflict commitment 0.03723 s" in out
    rows = [line for line in out.splitlines() if line.startswith("| greedy")]
    assert [r.split(" | ")[:3] for r in rows[:2]] == [
        ["| greedy original", "5", "1 / 2"],
        ["| greedy gothru", "5", "1 / 1"],
    ]
    assert [r.split(" | ")[:2] for r in rows[2:]] == [["| greedy original", "1"], ["| greedy gothru", "1"]]
    assert rows[1].split(" | ")[14:17] == ["0.0 / 0.0 (n/a)", "0 / 0", "PASS"]  # GoThru: no robot collisions
    assert "Table 1" not in out and "Lone-robot legs" not in out
    assert out.rstrip().splitlines()[-1].startswith("PASS ")
