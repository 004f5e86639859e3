"""bench_kernel.py's side-by-side mode: part B in two installs, alternately, from fresh processes.

The timings themselves are not asserted (machines differ); what is: the options go together, every size
gets a row with both sides' numbers and their ratio, and both sides really timed the scene (a worker that
fails stops the bench with its error instead of printing a table).
"""

from __future__ import annotations

import argparse
import importlib.util
import re
import sys
from pathlib import Path

import pytest

BENCH = Path(__file__).resolve().parents[2] / "benchmarks" / "bench_kernel.py"


def bench():
    spec = importlib.util.spec_from_file_location("bench_kernel", BENCH)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_baseline_options_go_together(capsys):
    with pytest.raises(SystemExit):
        bench().main(["--baseline-python", sys.executable])
    assert "--baseline-python and --baseline-script go together" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        bench().main(["--baseline-python", sys.executable, "--baseline-script", str(BENCH), "--rounds", "0"])
    assert "--rounds must be >= 1" in capsys.readouterr().err


def test_one_round_per_side_prints_both_and_the_ratio(capsys):
    module = bench()
    args = argparse.Namespace(rounds=2, seed=3, baseline_python=sys.executable, baseline_script=str(BENCH))
    assert module.compare_fleet(args, {20: 0.3, 100: 0.2}) == 0
    out = capsys.readouterr().out
    row = re.compile(r"^\| (\d+) \| ([\d.]+) \| ([\d.]+) \| ([\d.]+) \|", re.M)
    rows = {int(m[0]): m[1:] for m in row.findall(out)}
    assert set(rows) == {20, 100}
    for ours, base, ratio in rows.values():
        assert float(ours) > 0 and float(base) > 0
        assert float(ratio) == pytest.approx(float(ours) / float(base), rel=0.01, abs=0.002)


def test_a_failing_worker_stops_the_bench(tmp_path):
    broken = tmp_path / "bench_kernel.py"
    broken.write_text("def bench_fleet(n, rng, seconds):\n    raise RuntimeError('no such API')\n")
    with pytest.raises(SystemExit, match="no such API"):
        bench().fleet_round(sys.executable, str(broken), 1, {20: 0.1})
