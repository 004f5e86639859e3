"""Halving the kernel step must not change the warehouse's behaviour beyond statistical noise.

The evade probabilities are rescaled per step so that their per-second rates do not depend on dt, and
every other rule is a continuous-time rule sampled more finely. Over independent seeds, letters placed and
conflicts per robot-second at dt = 1/60 and 1/120 s must then agree within sampling noise: a two-sample
bound |mean_a - mean_b| < 3 * sqrt(s_a^2 / n + s_b^2 / n) (about a 0.3 % false alarm rate for a
difference that is really 0). Conflicts are counted per step evaluation of a continuous condition, so
their rate is additionally held to 15 % relative, a tolerance wide enough for the one-step latency of the
cone test (at most dt of each ~0.25 s manoeuvre cycle, 7 %) yet tight enough to catch per-step counting.
"""

from __future__ import annotations

import numpy as np

from ei_framework.sim.simulation import Simulation
from tests.sim.simkit import make_spec

SEEDS = range(8)
ROBOTS = 20
DURATION_S = 120.0


def samples(dt: float) -> tuple[np.ndarray, np.ndarray]:
    letters, conflict_rates = [], []
    for seed in SEEDS:
        spec = make_spec(robots=ROBOTS, duration_s=DURATION_S, window_s=60.0, seed=seed, dt_s=dt)
        summary = Simulation(spec).run()
        letters.append(summary["letters_placed"])
        conflict_rates.append(summary["conflicts"] / (ROBOTS * DURATION_S))
    return np.array(letters, dtype=float), np.array(conflict_rates)


def within_noise(a: np.ndarray, b: np.ndarray) -> tuple[bool, float, float]:
    pooled_se = float(np.sqrt(a.var(ddof=1) / len(a) + b.var(ddof=1) / len(b)))
    diff = abs(float(a.mean() - b.mean()))
    return diff < 3.0 * pooled_se, diff, pooled_se


def test_halving_dt_keeps_throughput_and_conflict_rate():
    letters_60, conflicts_60 = samples(1.0 / 60.0)
    letters_120, conflicts_120 = samples(1.0 / 120.0)
    # Sanity floor: both step sizes make the warehouse work at all.
    assert letters_60.min() > 0 and letters_120.min() > 0
    ok, diff, se = within_noise(letters_60, letters_120)
    assert ok, f"letters placed: mean diff {diff:.2f} >= 3 x pooled SE {se:.2f}"
    ok, diff, se = within_noise(conflicts_60, conflicts_120)
    assert ok, f"conflicts per robot-second: mean diff {diff:.4f} >= 3 x pooled SE {se:.4f}"
    relative = abs(conflicts_60.mean() / conflicts_120.mean() - 1.0)
    assert relative < 0.15, f"conflict rate changes by {relative:.1%} when dt is halved"
