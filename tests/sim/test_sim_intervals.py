"""Interval books: active + passive time is conserved, and every conflict starts exactly one manoeuvre.

The kernel log is captured as the simulation drains it, and the books are recomputed here by pairing
each robot's CONFLICT/BLOCKED event with its next MANOEUVRE_DONE, independently of IntervalBook's
telescoping sums.
"""

from __future__ import annotations

import numpy as np
import pytest

from ei_framework import _kernel
from ei_framework.sim.simulation import Simulation
from tests.sim.simkit import make_spec, run_capturing_chunks


def run_capturing_log(**fields):
    sim = Simulation(make_spec(**fields))
    summary, chunks = run_capturing_chunks(sim)
    return sim, summary, np.concatenate(chunks)


@pytest.mark.parametrize("use_reflexes", [True, False])
def test_active_plus_passive_is_the_window_and_conflicts_pair_with_manoeuvres(use_reflexes):
    sim, summary, log = run_capturing_log(
        robots=20, duration_s=60.0, window_s=30.0, seed=2, use_reflexes=use_reflexes
    )
    now = sim.fleet.time
    window = summary["window_seconds"]
    assert window == pytest.approx(30.0, abs=1e-6)
    active = sim.intervals.active_seconds(now)
    passive = sim.intervals.passive_seconds(now)
    np.testing.assert_allclose(active + passive, window, atol=1e-6)
    assert np.all(active >= -1e-9) and np.all(passive >= -1e-9)

    window_start = now - window
    starts_kind = (log["kind"] == _kernel.CONFLICT) | (log["kind"] == _kernel.BLOCKED)
    done_kind = log["kind"] == _kernel.MANOEUVRE_DONE
    expected_active = np.zeros(sim.fleet.robot_count)
    for robot in range(sim.fleet.robot_count):
        mine = log[log["robot"] == robot]
        is_start = starts_kind[log["robot"] == robot]
        is_done = done_kind[log["robot"] == robot]
        opened = None
        for event, start, done in zip(mine, is_start, is_done, strict=True):
            if start:
                assert opened is None, f"robot {robot}: a conflict at {event['time']} inside a manoeuvre"
                opened = float(event["time"])
            elif done:
                assert opened is not None, f"robot {robot}: manoeuvre done at {event['time']} without start"
                expected_active[robot] += max(0.0, float(event["time"]) - max(opened, window_start))
                opened = None
        # A manoeuvre still open at the end is the one the kernel reports as running.
        still_open = sim.fleet.manoeuvre_kinds[robot] != _kernel.MANOEUVRE_NONE
        assert (opened is not None) == still_open
        if opened is not None:
            expected_active[robot] += now - max(opened, window_start)
    np.testing.assert_allclose(active, expected_active, atol=1e-6)

    # Every conflict or blocked event started exactly one manoeuvre.
    n_starts = int(starts_kind.sum())
    n_open = int(np.count_nonzero(np.asarray(sim.fleet.manoeuvre_kinds) != _kernel.MANOEUVRE_NONE))
    assert int(done_kind.sum()) == n_starts - n_open
    assert summary["conflicts"] == n_starts > 0
    if not use_reflexes:
        assert summary["python_decisions"] == n_starts
