"""Telemetry recomputes EI from the kernel log; it must agree with what the coordinator computed online.

The coordinator's costs are attributed here to the decision they reward (each robot's previous one), so
the per-action table of the run record can be rebuilt from online data alone and compared. The runs take
the Python path (use_kernel_learner=False): only there does the coordinator see every decision online.
"""

from __future__ import annotations

from collections import defaultdict

import numpy as np
import pytest

from ei_framework.api import LEARNERS, METHODS, ActionSet, Learner, build_params
from ei_framework.sim.motion import MotionConfig
from ei_framework.sim.run_spec import PluginChoice, RunSpec
from ei_framework.sim.simulation import Simulation
from ei_framework.sim.telemetry import final_parameters
from ei_framework.world.config import WorldConfig

DURATION_S, WINDOW_S = 60.0, 30.0


def method(name, **params):
    return PluginChoice(name, build_params(METHODS.get(name), "method", params))


def run(action_choices, seed):
    spec = RunSpec(
        world=WorldConfig(),
        motion=MotionConfig(),
        allocator=PluginChoice("simple", None),
        method=method("original"),
        learner=PluginChoice("stateless_q", build_params(LEARNERS.get("stateless_q"), "learner", {})),
        actions=tuple(action_choices),
        robots=20,
        seed=seed,
        duration_s=DURATION_S,
        window_s=WINDOW_S,
        use_kernel_learner=False,
    )
    sim = Simulation(spec, trace_decisions=True)
    episodes = []
    listener = sim.on_episodes

    def capture(robot, time, active, passive, action, settled):
        episodes.append((robot, time, active, passive))
        listener(robot, time, active, passive, action, settled)

    sim.on_episodes = capture
    summary = sim.run()
    sim.captured_episodes = [np.concatenate(column) for column in zip(*episodes, strict=True)]
    return sim, summary


def online_episodes(coordinator):
    """(robot, decision time, action, cost) for every decision the coordinator later rewarded."""
    previous: dict[int, tuple[float, int]] = {}
    costs = iter(coordinator.costs)
    out = []
    for robot, t, action in zip(
        coordinator.decision_robots, coordinator.decision_times, coordinator.decision_actions, strict=True
    ):
        if robot in previous:
            out.append((robot, *previous[robot], next(costs)))
        previous[robot] = (t, action)
    assert next(costs, None) is None, "more costs than rewarded decisions"
    return out, previous


ACTION_SETS = {
    "original": [method("original")],
    "original+repel+best_evade": [
        method("original"),
        method("repel", duration_ms=200),
        method("best_evade", duration_ms=200),
    ],
}


@pytest.mark.parametrize("name", sorted(ACTION_SETS))
def test_telemetry_costs_equal_the_online_costs(name):
    sim, summary = run(ACTION_SETS[name], seed=1)
    coordinator = sim.coordinator
    learning = summary["learning"]
    assert learning["learner"] == "stateless_q" and learning["reward"] == "ei"
    labels = learning["actions"]
    assert coordinator.reflex_action is None
    assert coordinator.decisions == summary["conflicts"] > 100

    # Multisets: EI from the log's episodes equals EI the coordinator computed online, whole run.
    robots, times, active, passive = sim.captured_episodes
    order = np.argsort(robots, kind="stable")  # chunk by chunk, then by robot: each robot's in time order
    robots, times, active, passive = robots[order], times[order], active[order], passive[order]
    from_log = [coordinator.reward.cost(a, p) for a, p in zip(active, passive, strict=True)]
    online, last = online_episodes(coordinator)
    assert len(from_log) == len(online) == len(coordinator.costs)
    np.testing.assert_allclose(sorted(from_log), sorted(coordinator.costs), rtol=0, atol=1e-12)
    # And in order: per robot, conflict by conflict, the same decision times and the same costs.
    by_robot = sorted(online, key=lambda e: e[0])  # stable: each robot's decisions stay in time order
    assert [(int(r), float(t)) for r, t in zip(robots, times, strict=True)] == [
        (r, t) for r, t, _, _ in by_robot
    ]
    np.testing.assert_allclose(from_log, [c for *_, c in by_robot], rtol=0, atol=1e-12)

    # Per-action window table rebuilt from online data only.
    window_start = DURATION_S - WINDOW_S
    by_label: dict[str, list[float]] = defaultdict(list)
    for _, t, action, cost in online:
        # Events are stamped with the end of their step: one at the window start is the step before it.
        if t > window_start:
            by_label[labels[action]].append(cost)
    table = learning["per_action_window"]
    assert sorted(table) == sorted(by_label)
    for label, costs in by_label.items():
        assert table[label]["chosen"] == len(costs)
        assert table[label]["mean_cost"] == pytest.approx(np.mean(costs), abs=1e-12)
    window_costs = [c for costs in by_label.values() for c in costs]
    assert learning["mean_cost_window"] == pytest.approx(np.mean(window_costs), abs=1e-12)

    # Chosen counts add up to the window's conflicts, less each robot's last one (its cost is unknown).
    decided_in_window = sum(t > window_start for t in coordinator.decision_times)
    assert decided_in_window == sum(summary["conflicts_window"].values())
    censored = sum(t > window_start for t, _ in last.values())
    assert sum(entry["chosen"] for entry in table.values()) == decided_in_window - censored


def test_timeline_bins_cover_every_rewarded_decision():
    sim, summary = run(ACTION_SETS["original+repel+best_evade"], seed=2)
    learning = summary["learning"]
    online, _ = online_episodes(sim.coordinator)
    bins = learning["timeline"]
    assert [b["t0_s"] for b in bins] == [0.0]  # a 60-s run fits in one 60-s bin
    assert sum(e["chosen"] for e in bins[0]["actions"].values()) == len(online)
    assert sum(learning["final_greedy"].values()) == 20


class MemberTable(Learner):
    """A learner whose greedy member per (robot, class) is a fixed table (None: does not choose members)."""

    Params = None
    plugin_name = "member_table"

    def __init__(self, table):
        labels = ("a(1)", "a(2)", "b(1)", "b(2)", "b(3)")
        super().__init__(
            None, ActionSet.of((label[0], label) for label in labels), len(table), 1, np.random.default_rng(0)
        )
        self.table = table

    def choose(self, robot, state):
        return 0

    def update(self, robot, action, cost, state, next_state):
        pass

    def greedy_member(self, robot, cls):
        return self.table[robot][cls]


def test_final_parameters_are_the_member_most_robots_would_use():
    # Class a: members 0, 0, 1 -> a(1); class b: 4, 3, 4 -> b(3).
    learner = MemberTable([[0, 4], [0, 3], [1, 4]])
    assert final_parameters(learner) == {"a": "a(1)", "b": "b(3)"}


def test_a_learner_that_does_not_choose_members_has_no_final_parameters():
    assert final_parameters(MemberTable([[None, None], [None, None]])) is None
    stateless = LEARNERS.get("stateless_q")
    learner = stateless(
        stateless.Params(), ActionSet.of([("a", "a(1)"), ("a", "a(2)")]), 2, 1, np.random.default_rng(0)
    )
    assert learner.greedy_member(0, 0) is None
    assert final_parameters(learner) is None


def test_the_record_has_final_parameters_only_for_a_learner_with_members():
    _, summary = run([method("repel", duration_ms=200), method("repel", duration_ms=500)], seed=1)
    assert "final_parameter" not in summary["learning"]  # stateless_q
