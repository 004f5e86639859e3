"""Episodes folded in chunk by chunk give the same learning tables, bit for bit, as the whole run at once.

The reference here is an unbounded computation from the event log: keep every decision point and manoeuvre
end of the run, sort them all by robot at the end, find every episode, cost them all and mask per bin and
per action. It is rebuilt from the log chunks the simulation drained (captured as it drains them) and
compared with the record's ``learning`` object with ``==`` on floats. The drain interval is shortened for
some cases so that many episodes straddle drains. The kernel's books, fed a synthetic log, must find the
same episodes wherever they are drained.
"""

from __future__ import annotations

import numpy as np
import pytest

from ei_framework import _kernel
from ei_framework.api import LEARNERS, METHODS, STATE_FEATURES, build_params
from ei_framework.sim import simulation as simulation_module
from ei_framework.sim.run_spec import PluginChoice
from ei_framework.sim.simulation import Simulation
from tests.sim.simkit import make_spec, run_capturing_chunks, whole_run_tables

LOG_DTYPE = np.dtype(
    {
        "names": ["time", "robot", "kind", "other_kind", "other", "action"],
        "formats": ["<f8", "<i4", "i1", "i1", "<i4", "<i2"],
    }
)


def method(name, **params):
    return PluginChoice(name, build_params(METHODS.get(name), "method", params))


def learner(name, **params):
    return PluginChoice(name, build_params(LEARNERS.get(name), "learner", params))


BASE = (method("original"), method("repel", duration_ms=200), method("best_evade", duration_ms=200))
POSITION = PluginChoice("position", build_params(STATE_FEATURES.get("position"), "state", {}))
CASES = {
    # name: (RunSpec fields, drain interval s, who decides)
    "reflex original, 190 s": (dict(robots=20, duration_s=190.0, window_s=100.0), 120.0, "reflex"),
    "reflex original, short drains": (
        dict(robots=15, duration_s=130.0, window_s=130.0, seed=3), 7.0, "reflex"
    ),
    "python path original": (
        dict(robots=12, duration_s=125.0, window_s=60.0, use_reflexes=False), 11.0, "python"
    ),
    "python stateless_q": (
        dict(robots=20, duration_s=150.0, window_s=75.0, learner=learner("stateless_q"), actions=BASE,
             use_kernel_learner=False, seed=1),
        13.0,
        "python",
    ),
    "kernel multistate_q with position": (
        dict(robots=20, duration_s=180.0, window_s=120.0, learner=learner("multistate_q"), actions=BASE,
             state=(POSITION,), seed=4),
        120.0,
        "kernel",
    ),
}  # fmt: skip


@pytest.mark.parametrize("name", sorted(CASES))
def test_streaming_tables_equal_the_whole_run_computation(name, monkeypatch):
    fields, drain_s, decider = CASES[name]
    monkeypatch.setattr(simulation_module, "LOG_DRAIN_INTERVAL_S", drain_s)
    sim = Simulation(make_spec(**fields), trace_decisions=True)
    summary, chunks = run_capturing_chunks(sim)
    assert len(chunks) >= 2
    coordinator = sim.coordinator
    if coordinator.reflex_action is not None:
        assert decider == "reflex"
    else:
        assert decider == ("kernel" if coordinator.kernel_learner else "python")
    spec = sim.spec
    expected = whole_run_tables(
        chunks, spec.robots, sim.coordinator, spec.duration_s - spec.window_s, summary["sim_seconds"]
    )
    learning = summary["learning"]
    got = {k: learning[k] for k in expected}
    assert got == expected  # floats compared exactly
    assert sum(e["chosen"] for b in learning["timeline"] for e in b["actions"].values()) > 100


def synthetic_log(rng, n_robots, n_events):
    """Random alternating conflict / manoeuvre-done events per robot, merged in time order."""
    rows = []
    for r in range(n_robots):
        t = 0.0
        for k in range(n_events):
            t += float(rng.choice([0.0, 0.25, 1.0, rng.exponential(2.0)]))  # ties included
            kind = _kernel.CONFLICT if k % 2 == 0 else _kernel.MANOEUVRE_DONE
            if kind == _kernel.CONFLICT and rng.random() < 0.2:
                kind = _kernel.BLOCKED
            rows.append((t, r, kind, 0, -1, int(rng.integers(0, 3))))
        rows.append((t + 0.5, r, _kernel.ARRIVED, 0, -1, -1))  # other kinds are ignored
    log = np.array(rows, dtype=LOG_DTYPE)
    return log[np.argsort(log["time"], kind="stable")]


def book(log, n_robots, drains):
    """Feed ``log`` to fresh kernel books event by event, draining episodes after the given event counts."""
    found = []
    settled_at: list[float] = []
    books = _kernel.IntervalBooks(n_robots)
    books.keep_episodes = True
    drains = set(drains) | {len(log)}
    for k, event in enumerate(log.tolist(), start=1):
        time, robot, kind, other_kind, _, action = event
        books.record(time, robot, kind, other_kind, action)
        if k in drains:
            *columns, settled = books.drain_episodes(time)  # robot, time, active, passive, action
            found.extend(zip(*(c.tolist() for c in columns), strict=True))
            settled_at.append(settled)
    return sorted(found, key=lambda e: e[0]), settled_at  # stable: each robot's in time order


@pytest.mark.parametrize("seed", range(4))
def test_draining_anywhere_finds_the_same_episodes_once(seed):
    rng = np.random.default_rng(seed)
    log = synthetic_log(rng, n_robots=5, n_events=41)
    whole, _ = book(log, 5, [])
    # Each robot has 21 decision points alternating with 20 ends: 20 episodes, the last decision censored.
    assert len(whole) == 5 * 20
    for r in range(5):
        mine = log[(log["robot"] == r) & (log["kind"] != _kernel.ARRIVED)]
        expected = [
            (r, float(mine["time"][k]), float(mine["time"][k + 1] - mine["time"][k]),
             float(mine["time"][k + 2] - mine["time"][k + 1]), int(mine["action"][k]))
            for k in range(0, len(mine) - 2, 2)
        ]  # fmt: skip
        assert [e for e in whole if e[0] == r] == expected
    for _ in range(5):
        cuts = rng.choice(np.arange(1, len(log)), size=int(rng.integers(1, 40)), replace=False)
        pieces, settled = book(log, 5, cuts.tolist())
        assert pieces == whole
        assert settled == sorted(settled)


def test_no_episode_starts_before_the_settled_time_it_was_promised():
    rng = np.random.default_rng(9)
    log = synthetic_log(rng, n_robots=4, n_events=31)
    books = _kernel.IntervalBooks(4)
    books.keep_episodes = True
    promised: list[float] = []
    late = []
    for part in np.array_split(log, 17):
        for time, robot, kind, other_kind, _, action in part.tolist():
            books.record(time, robot, kind, other_kind, action)
        _, time, _, _, _, settled = books.drain_episodes(float(part["time"][-1]))
        if promised and len(time) and time.min() < promised[-1]:
            late.append(float(time.min()))
        promised.append(settled)
    assert not late and len(promised) == 17
