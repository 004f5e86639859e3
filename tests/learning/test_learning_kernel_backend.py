"""The kernel learner backend decides exactly as the Python learners it replicates.

Each case runs twice: decided by the kernel-resident Q learner, and decided in Python by the reference
learner (stateless_q or multistate_q), whose ``random`` is by default a ``_kernel.Random`` of the same seed,
so both draw the same numbers. Everything the run reports -- letters, conflicts, collisions, the learning
telemetry -- and every Q value must then be identical; only ``python_decisions`` tells the paths apart.
Also checked: which configurations may use the kernel, and that forcing the Python path still works.
"""

from __future__ import annotations

import dataclasses
import random

import numpy as np
import pytest

from ei_framework import _kernel
from ei_framework.api import LEARNERS, METHODS, REWARDS, STATE_FEATURES, Reward, build_params
from ei_framework.cli.run_config import configured_action_set
from ei_framework.sim.coordinator import Coordinator
from ei_framework.sim.motion import MotionConfig
from ei_framework.sim.run_spec import PluginChoice, RunSpec
from ei_framework.sim.simulation import Simulation
from ei_framework.world.config import WorldConfig
from tests.sim.simkit import comparable

PAPER_BASE = configured_action_set("paper_base")
CASES = {
    "random": ("random", ()),
    "stateless_q": ("stateless_q", ()),
    "multistate_q[position]": ("multistate_q", ("position",)),
    "multistate_q[position,heading,task]": ("multistate_q", ("position", "heading", "task")),
}


def choice(registry, name, kind, **params):
    return PluginChoice(name, build_params(registry.get(name), kind, params))


def learning_spec(learner: str, state: tuple[str, ...] = (), actions=PAPER_BASE, **fields) -> RunSpec:
    return RunSpec(
        world=WorldConfig(),
        motion=MotionConfig(),
        allocator=PluginChoice("simple", None),
        method=choice(METHODS, "original", "method"),
        robots=20,
        duration_s=60.0,
        window_s=30.0,
        seed=0,
        learner=choice(LEARNERS, learner, "learner"),
        actions=tuple(actions),
        actions_name="paper_base",
        state=tuple(choice(STATE_FEATURES, s, "state") for s in state),
        **fields,
    )


def q_tables(sim: Simulation) -> dict[tuple[int, int], list[float]]:
    """Every (robot, state) row of the Python learner's tables."""
    learner = sim.coordinator.learner
    rows = {}
    for robot, table in enumerate(learner.q):
        for state, row in table.items() if isinstance(table, dict) else [(0, table)]:
            rows[robot, state] = list(row)
    return rows


@pytest.mark.parametrize("case", sorted(CASES))
def test_kernel_learner_equals_the_python_learner_on_the_same_stream(case):
    learner, state = CASES[case]
    spec = learning_spec(learner, state)

    kernel = Simulation(spec)
    assert kernel.coordinator.kernel_learner
    kernel_summary = comparable(kernel.run())

    python = Simulation(dataclasses.replace(spec, use_kernel_learner=False))
    assert not python.coordinator.kernel_learner and not python.fleet.has_learner
    assert isinstance(python.coordinator.learner.random, _kernel.Random)  # the backend stream, by default
    python_summary = comparable(python.run())

    assert kernel_summary.pop("python_decisions") == 0
    assert python_summary.pop("python_decisions") == python_summary["conflicts"] > 1000
    assert kernel_summary == python_summary
    learning = kernel_summary["learning"]
    assert len(learning["per_action_window"]) == len(PAPER_BASE), "every action was tried"
    assert sum(learning["final_greedy"].values()) == 20

    if learner == "random":  # rho 0: the kernel's table never moves off zero
        assert all(not kernel.fleet.learner_q(r, 0).any() for r in range(20))
        return
    # The tables themselves, row by row (Python also creates rows when the telemetry reads them).
    python_rows = q_tables(python)
    for robot in range(20):
        for s in kernel.fleet.learner_states(robot):
            assert (robot, s) in python_rows
    for (robot, s), row in python_rows.items():
        assert kernel.fleet.learner_q(robot, s).tolist() == row, f"robot {robot}, state {s}"


def test_kernel_hierarchical_learner_equals_the_python_one():
    """Class then member, over the paper's sweep of 4 classes x 16 durations, draw for draw.

    The Python learner draws from random.Random, as it always has; the kernel from its MersenneRandom.
    """
    sweep = configured_action_set("paper_sweep")
    spec = dataclasses.replace(learning_spec("hierarchical_q", actions=sweep), actions_name="paper_sweep")
    kernel = Simulation(spec)
    assert kernel.coordinator.kernel_learner and kernel.coordinator.kernel_classes
    kernel_summary = comparable(kernel.run())
    python = Simulation(dataclasses.replace(spec, use_kernel_learner=False))
    assert not python.fleet.has_learner
    assert type(python.coordinator.learner.random) is random.Random
    python_summary = comparable(python.run())

    assert kernel_summary.pop("python_decisions") == 0
    # Longer manoeuvres than paper_base's: fewer conflicts in the same 60 s.
    assert python_summary.pop("python_decisions") == python_summary["conflicts"] > 500
    assert kernel_summary == python_summary
    learning = kernel_summary["learning"]
    assert set(learning["final_parameter"]) == {"repel", "noise", "aggression", "best_evade"}
    assert len(learning["per_action_window"]) > 16, "members of several classes were tried"

    learner = python.coordinator.learner
    for robot in range(20):
        assert kernel.fleet.learner_class_q(robot) == learner.class_q[robot]
        row = kernel.fleet.learner_q(robot, 0).tolist()
        for cls, members in enumerate(learner.members):
            assert [row[a] for a in members] == learner.member_q[robot][cls]
            assert kernel.fleet.learner_greedy_member(robot, cls) == learner.greedy_member(robot, cls)
        assert kernel.fleet.learner_greedy(robot, 0) == learner.greedy_action(robot, 0)
    assert any(any(q) for q in learner.class_q), "the tables learned"


def test_the_log_carries_the_kernel_learners_choices_only():
    spec = learning_spec("stateless_q")
    for use_kernel_learner in (True, False):
        short = dataclasses.replace(spec, duration_s=10.0, window_s=5.0)
        sim = Simulation(dataclasses.replace(short, use_kernel_learner=use_kernel_learner))
        fleet = sim.fleet
        sim.executor.start(0.0)
        while fleet.advance(10.0) is not None:
            pass  # the executor's events are not served: only the first legs are driven
        log = fleet.drain_log()
        decided = np.isin(log["kind"], (_kernel.CONFLICT, _kernel.BLOCKED))
        assert decided.sum() > 10
        if use_kernel_learner:
            assert np.all((log["action"][decided] >= 0) & (log["action"][decided] < len(PAPER_BASE)))
            assert np.all(log["action"][~decided] == -1)
        else:
            assert np.all(log["action"] == -1)


def test_forced_python_path_still_learns():
    spec = learning_spec("multistate_q", ("position",), use_kernel_learner=False)
    sim = Simulation(spec)
    summary = sim.run()
    assert not sim.coordinator.kernel_learner
    assert summary["python_decisions"] == summary["conflicts"] > 1000
    assert len(summary["learning"]["per_action_window"]) == len(PAPER_BASE)


class HalfEi(Reward):
    """Half the EI: a reward the kernel does not have (not registered: only a Coordinator sees it)."""

    @dataclasses.dataclass(frozen=True)
    class Params:
        """No parameters."""

    def cost(self, active_s: float, passive_s: float) -> float:
        """EI / 2."""
        total = active_s + passive_s
        return 0.5 if total == 0 else 0.5 * active_s / total


@pytest.mark.parametrize(
    ("label", "changes", "kernel"),
    [
        ("stateless_q over reflexes", {}, True),
        ("use_reflexes=false sends everything to Python", {"use_reflexes": False}, False),
        ("use_kernel_learner=false", {"use_kernel_learner": False}, False),
        (
            "hierarchical_q: class, then member",
            {"learner": choice(LEARNERS, "hierarchical_q", "learner")},
            True,
        ),
        (
            "a learner without a kernel program",
            {"learner": choice(LEARNERS, "hierarchical_q", "learner"), "learner_without_program": True},
            False,
        ),
        ("random: always exploring", {"learner": choice(LEARNERS, "random", "learner")}, True),
        (
            "an action without a reflex",
            {"actions": (choice(METHODS, "original", "method"), choice(METHODS, "dynamic_window", "method"))},
            False,
        ),
        ("fixed uses the method's reflex, not a learner", {"learner": PluginChoice("fixed", None)}, False),
    ],
)
def test_which_configurations_the_kernel_decides(label, changes, kernel, monkeypatch):
    changes = dict(changes)
    if changes.pop("learner_without_program", False):
        monkeypatch.setattr(LEARNERS.get("hierarchical_q"), "kernel_program", lambda self: None)
    spec = dataclasses.replace(learning_spec("stateless_q"), **changes)
    sim = Simulation(spec)
    assert sim.coordinator.kernel_learner is kernel, label
    assert sim.fleet.has_learner is kernel, label
    assert (sim.executor.on_task_change is not None) is False, "no task feature, no task pushes"


def test_a_reward_the_kernel_lacks_keeps_the_python_path():
    sim = Simulation(learning_spec("stateless_q", use_kernel_learner=False))
    c = sim.coordinator
    again = Coordinator(c.actions, c.learner, HalfEi(HalfEi.Params()), [], sim, sim.fleet)
    assert not again.kernel_learner and not sim.fleet.has_learner
    ei = Coordinator(c.actions, c.learner, c.reward, [], sim, sim.fleet)
    assert ei.kernel_learner and sim.fleet.has_learner


def test_task_pushes_only_when_the_kernel_reads_the_task():
    with_task = Simulation(learning_spec("multistate_q", ("position", "task")))
    assert with_task.coordinator.task_feature is not None
    assert with_task.executor.on_task_change == with_task.coordinator.task_changed
    python = Simulation(learning_spec("multistate_q", ("position", "task"), use_kernel_learner=False))
    assert python.executor.on_task_change is None


def test_kernel_random_draws_like_the_learner_needs():
    a, b = _kernel.Random(5), _kernel.Random(5)
    draws = [a.random() for _ in range(1000)]
    assert draws == [b.random() for _ in range(1000)]
    assert all(0.0 <= u < 1.0 for u in draws)
    picks = [a.randrange(3) for _ in range(3000)]
    assert set(picks) == {0, 1, 2}
    assert all(abs(picks.count(k) - 1000) < 4 * np.sqrt(3000 * 2 / 9) for k in range(3))
    with pytest.raises(ValueError, match="empty range"):
        a.randrange(0)


@pytest.mark.parametrize("seed", [0, 1, 2**32 - 1, 2**32, 2**63 - 1, 8_417_325_096_153_227_412])
def test_mersenne_random_draws_as_the_standard_library(seed):
    """hierarchical_q keeps random.Random; the kernel learner must draw that very stream."""
    ours, theirs = _kernel.MersenneRandom(seed), random.Random(seed)
    for k in range(3000):  # past several refills of the 624-word state
        if k % 3:
            n = 1 + k % 70
            assert ours.randrange(n) == theirs.randrange(n), (seed, k, n)
        else:
            assert ours.random() == theirs.random(), (seed, k)
    with pytest.raises(ValueError, match="empty range"):
        ours.randrange(0)
    with pytest.raises(ValueError, match=r"needs n < 2\*\*32"):
        ours.randrange(2**32)


def test_a_learner_with_another_generator_keeps_the_python_path(monkeypatch):
    class Counter:
        """A generator the kernel cannot reproduce."""

        def __init__(self, seed: int) -> None:
            self.k = seed

        def random(self) -> float:
            self.k += 1
            return (self.k % 97) / 97

        def randrange(self, n: int) -> int:
            self.k += 1
            return self.k % n

    monkeypatch.setattr(LEARNERS.get("stateless_q"), "random_source", Counter)
    sim = Simulation(learning_spec("stateless_q"))
    assert not sim.coordinator.kernel_learner and not sim.fleet.has_learner
    assert isinstance(sim.coordinator.learner.random, Counter)


def test_reward_and_features_describe_themselves_for_the_kernel():
    ei = REWARDS.get("ei")(REWARDS.get("ei").Params())
    assert ei.kernel_reward() is not None
    world = WorldConfig()
    for name in ("position", "heading", "task"):
        cls = STATE_FEATURES.get(name)
        feature = cls(cls.Params(), world)
        assert feature.kernel_feature() is not None, name
