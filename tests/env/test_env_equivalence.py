"""A tabular Q learner driven through the environment reproduces the built-in ``stateless_q`` exactly.

The learner below uses only the PettingZoo API (``agent_iter``, ``last``, ``step``, ``action_space``) and
the environment's ``learner_seed``. It is the paper's stateless rule written out independently: the cost of
the previous action is the negated reward, Q(a) <- Q(a) + rho (cost - Q(a)), tables start at 0, and the
choice is epsilon-greedy on the smallest Q.

Its random numbers. The framework gives each run's learner one seed: ``Learner.seed``, the first
``integers(2**63)`` of ``default_rng(SeedSequence(seed).spawn(5)[4])`` (the fifth of the run's streams).
``stateless_q`` draws its choices from ``_kernel.Random(Learner.seed)``, the kernel's xoshiro256**
generator, exactly as the kernel learner does. The environment reports that seed as ``learner_seed``
(checked here against the derivation above), and the test learner seeds its own ``_kernel.Random`` with it,
making the draws ``KernelQ`` documents for the rule: one ``random()`` against epsilon, then one
``randrange`` over all actions, or, when not exploring, one ``randrange`` over the tied minima only if
there are several. Nothing else is shared with ``stateless_q``: no table, no helper.

If the environment handed out different decisions, in a different order, or different rewards, the runs
would part at the first difference (letters, collisions, conflicts, the learning telemetry per action and
over time, each robot's final greedy action): so equal summaries prove the same decision stream.
"""

from __future__ import annotations

import copy
from typing import Any

import numpy as np
import pytest

pytest.importorskip("pettingzoo")

import ei_framework
from ei_framework import _kernel
from ei_framework.env import env

RHO = 0.5
EPSILON = 0.1


class TabularQ:
    """Stateless epsilon-greedy Q-learning over each agent's rewards, one table per agent."""

    def __init__(self, n_actions: int, draws: Any, rho: float = RHO, epsilon: float = EPSILON) -> None:
        self.n_actions = n_actions
        self.draws = draws
        self.rho = rho
        self.epsilon = epsilon
        self.q: dict[str, list[float]] = {}
        self.previous: dict[str, int] = {}

    def act(self, agent: str, reward: float) -> int:
        q = self.q.setdefault(agent, [0.0] * self.n_actions)
        if agent in self.previous:
            a = self.previous[agent]
            q[a] += self.rho * (-reward - q[a])
        if self.draws.random() < self.epsilon:
            action = self.draws.randrange(self.n_actions)
        else:
            smallest = min(q)
            tied = [a for a, value in enumerate(q) if value == smallest]
            action = tied[0] if len(tied) == 1 else tied[self.draws.randrange(len(tied))]
        self.previous[agent] = action
        return action

    def greedy(self, agent: str) -> int:
        q = self.q.get(agent, [0.0] * self.n_actions)
        return q.index(min(q))


def drive(overrides: list[str], seed: int) -> tuple[dict[str, Any], TabularQ]:
    warehouse = env(overrides)
    warehouse.reset(seed=seed)
    stream = np.random.default_rng(np.random.SeedSequence(seed).spawn(5)[4])
    assert warehouse.unwrapped.learner_seed == int(stream.integers(2**63))
    learner = TabularQ(
        warehouse.action_space(warehouse.agents[0]).n, _kernel.Random(warehouse.unwrapped.learner_seed)
    )
    for agent in warehouse.agent_iter():
        _, reward, terminated, truncated, _ = warehouse.last(observe=False)
        warehouse.step(None if terminated or truncated else learner.act(agent, reward))
    summary = warehouse.unwrapped.summary(
        final_greedy={agent: learner.greedy(agent) for agent in warehouse.unwrapped.possible_agents}
    )
    return summary, learner


class MultiStateTabularQ:
    """Q-learning over the state the observation's one-hot feature blocks spell, one table per agent.

    Q(s,a) <- Q(s,a) + rho (cost + gamma min Q(s') - Q(s,a)), s the state observed at the agent's previous
    decision and s' at this one; the choice as TabularQ's, on the row of s'.
    """

    def __init__(self, blocks: list[slice], n_actions: int, draws: Any, gamma: float = 0.7) -> None:
        self.blocks = blocks
        self.n_actions = n_actions
        self.draws = draws
        self.gamma = gamma
        self.q: dict[str, dict[tuple[int, ...], list[float]]] = {}
        self.previous: dict[str, tuple[tuple[int, ...], int]] = {}

    def state(self, observation: np.ndarray) -> tuple[int, ...]:
        return tuple(int(np.argmax(observation[block])) for block in self.blocks)

    def row(self, agent: str, state: tuple[int, ...]) -> list[float]:
        return self.q.setdefault(agent, {}).setdefault(state, [0.0] * self.n_actions)

    def act(self, agent: str, observation: np.ndarray, reward: float) -> int:
        state = self.state(observation)
        if agent in self.previous:
            before, a = self.previous[agent]
            row = self.row(agent, before)
            target = -reward + self.gamma * min(self.row(agent, state))
            row[a] += RHO * (target - row[a])
        q = self.row(agent, state)
        if self.draws.random() < EPSILON:
            action = self.draws.randrange(self.n_actions)
        else:
            smallest = min(q)
            tied = [a for a, value in enumerate(q) if value == smallest]
            action = tied[0] if len(tied) == 1 else tied[self.draws.randrange(len(tied))]
        self.previous[agent] = (state, action)
        return action

    def greedy(self, agent: str, observation: np.ndarray) -> int:
        q = self.row(agent, self.state(observation))
        return q.index(min(q))


def test_env_multistate_learner_equals_multistate_q():
    """The same for multistate_q over state=[position,heading], its state read from the observation."""
    overrides = ["robots=20", "actions=paper_base", "duration=60", "window=30", "state=[position,heading]"]
    warehouse = env(overrides)
    warehouse.reset(seed=1)
    names = warehouse.unwrapped.observation_names
    blocks = [
        slice(names.index(f"{feature}[0]"), names.index(f"{feature}[{size - 1}]") + 1)
        for feature, size in (("position", 40), ("heading", 40))
    ]
    learner = MultiStateTabularQ(blocks, 5, _kernel.Random(warehouse.unwrapped.learner_seed))
    final = {}
    for agent in warehouse.agent_iter():
        observation, reward, terminated, truncated, _ = warehouse.last()
        if terminated or truncated:
            final[agent] = learner.greedy(agent, observation)  # the state the run ends in
            warehouse.step(None)
        else:
            warehouse.step(learner.act(agent, observation, reward))
    through_env = warehouse.unwrapped.summary(final_greedy=final)
    builtin = [
        *overrides,
        "seed=1",
        "learner=multistate_q",
        f"learner.rho={RHO}",
        f"learner.epsilon={EPSILON}",
    ]
    python_path = ei_framework.run([*builtin, "use_kernel_learner=false"])[0]
    kernel_path = ei_framework.run(builtin)[0]
    assert kernel_path["python_decisions"] == 0
    assert comparable(through_env) == comparable(python_path)
    assert comparable(through_env, decisions=False) == comparable(kernel_path, decisions=False)
    assert sum(len(rows) for rows in learner.q.values()) > 2 * len(learner.q)  # several states per robot


def comparable(record: dict[str, Any], *, decisions: bool = True) -> dict[str, Any]:
    """A record without what names the learner, the measured wall time and the echoed config."""
    out = copy.deepcopy({k: v for k, v in record.items() if k not in ("wall_seconds", "config", "method")})
    del out["learning"]["learner"]
    if not decisions:
        del out["python_decisions"]
    return out


CASES = {
    "paper_base, 20 robots": (["robots=20", "actions=paper_base", "duration=120", "window=60"], 0),
    "relative set, 40 robots, seed 7": (["robots=40", "actions=relative", "duration=60", "window=30"], 7),
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_env_q_learner_equals_stateless_q(case):
    overrides, seed = CASES[case]
    through_env, learner = drive(overrides, seed)
    builtin = [
        *overrides,
        f"seed={seed}",
        "learner=stateless_q",
        f"learner.rho={RHO}",
        f"learner.epsilon={EPSILON}",
    ]
    python_path = ei_framework.run([*builtin, "use_kernel_learner=false"])[0]
    kernel_path = ei_framework.run(builtin)[0]

    assert python_path["python_decisions"] == through_env["python_decisions"] > 1000
    assert kernel_path["python_decisions"] == 0  # the kernel learner really decided
    assert through_env["method"].startswith("env(") and python_path["method"].startswith("stateless_q(")
    assert comparable(through_env) == comparable(python_path)
    assert comparable(through_env, decisions=False) == comparable(kernel_path, decisions=False)
    # The learner really learnt: its tables moved away from their starting zeros for most robots.
    assert sum(any(v != 0.0 for v in q) for q in learner.q.values()) >= 0.9 * len(learner.q)
