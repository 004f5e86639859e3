"""Interval books: the kernel's sums and episodes equal a pairing of the event log done here, event by event.

The kernel log is captured as the simulation drains it, and the books are recomputed here by walking each
robot's CONFLICT/BLOCKED and MANOEUVRE_DONE events in order: a decision closes a passive interval and opens
an active one, a manoeuvre's end the reverse, both clipped at the window's start; three consecutive such
events make an episode. Also: active + passive time is the window, and every conflict starts exactly one
manoeuvre.
"""

from __future__ import annotations

import numpy as np
import pytest

from ei_framework import _kernel
from ei_framework.sim.simulation import Simulation
from tests.sim.simkit import make_spec, run_capturing_chunks


def run_capturing(**fields):
    sim = Simulation(make_spec(**fields))
    episodes = []
    listener = sim.on_episodes

    def capture(robot, time, active, passive, action, settled):
        episodes.extend(zip(robot.tolist(), time.tolist(), active.tolist(), passive.tolist(), strict=True))
        listener(robot, time, active, passive, action, settled)

    sim.on_episodes = capture
    summary, chunks = run_capturing_chunks(sim)
    return sim, summary, np.concatenate(chunks), episodes


def paired(log, n_robots, window_start, now):
    """Per robot (active s, passive s) in the window and every episode, from the log alone."""
    active, passive = np.zeros(n_robots), np.zeros(n_robots)
    episodes = []
    for robot in range(n_robots):
        mine = log[log["robot"] == robot]
        since, in_manoeuvre = 0.0, False  # the run's start counts as a resume
        marks = []  # (time, is decision) of this robot
        for t, kind in zip(mine["time"].tolist(), mine["kind"].tolist(), strict=True):
            decision = kind in (_kernel.CONFLICT, _kernel.BLOCKED)
            if not decision and kind != _kernel.MANOEUVRE_DONE:
                continue
            assert decision != in_manoeuvre, f"robot {robot}: decision and manoeuvre end out of turn at {t} s"
            if t > window_start:
                (active if in_manoeuvre else passive)[robot] += t - max(since, window_start)
            since, in_manoeuvre = t, decision
            marks.append((t, decision))
        (active if in_manoeuvre else passive)[robot] += now - max(since, window_start)
        for k in range(0, len(marks) - 2, 2):
            (t0, _), (t1, _), (t2, _) = marks[k : k + 3]
            episodes.append((robot, t0, t1 - t0, t2 - t1))
    return active, passive, episodes


@pytest.mark.parametrize("use_reflexes", [True, False])
def test_kernel_books_equal_a_pairing_of_the_log(use_reflexes):
    sim, summary, log, episodes = run_capturing(
        robots=20, duration_s=60.0, window_s=30.0, seed=2, use_reflexes=use_reflexes
    )
    now = sim.fleet.time
    window = summary["window_seconds"]
    assert window == pytest.approx(30.0, abs=1e-6)
    active = sim.intervals.active_seconds(now)
    passive = sim.intervals.passive_seconds(now)
    n = sim.fleet.robot_count
    expected_active, expected_passive, expected_episodes = paired(log, n, now - window, now)
    np.testing.assert_allclose(active, expected_active, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(passive, expected_passive, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(active + passive, window, atol=1e-9)
    assert sorted(episodes, key=lambda e: e[0]) == expected_episodes  # exact: each is one difference
    assert len(expected_episodes) > 50

    # A manoeuvre still open at the end is the one the kernel reports as running.
    starts_kind = (log["kind"] == _kernel.CONFLICT) | (log["kind"] == _kernel.BLOCKED)
    done_kind = log["kind"] == _kernel.MANOEUVRE_DONE
    for robot in range(sim.fleet.robot_count):
        mine = log[(log["robot"] == robot) & (starts_kind | done_kind)]
        still_open = sim.fleet.manoeuvre_kinds[robot] != _kernel.MANOEUVRE_NONE
        assert (len(mine) > 0 and mine["kind"][-1] != _kernel.MANOEUVRE_DONE) == still_open

    # Every conflict or blocked event started exactly one manoeuvre.
    n_starts = int(starts_kind.sum())
    n_open = int(np.count_nonzero(np.asarray(sim.fleet.manoeuvre_kinds) != _kernel.MANOEUVRE_NONE))
    assert int(done_kind.sum()) == n_starts - n_open
    assert summary["conflicts"] == n_starts > 0
    assert sim.intervals.total_decisions == n_starts
    if not use_reflexes:
        assert summary["python_decisions"] == n_starts


def test_an_unanswered_conflict_is_reported_at_the_next_drain():
    sim = Simulation(make_spec(robots=20, duration_s=60.0, window_s=30.0, seed=2, use_reflexes=False))
    ignored = []

    def ignore_the_first(conflict):
        if not ignored:
            ignored.append(conflict)  # no manoeuvre: the robot's next decision comes inside the open interval
            return
        sim.coordinator.on_conflict(conflict)

    unhandled = r"do not alternate: robot \d+ decided .* \(that conflict went unhandled\)"
    with pytest.raises(RuntimeError, match=unhandled):
        for conflict in sim.decisions():
            ignore_the_first(conflict)
