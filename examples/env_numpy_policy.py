"""Train a small numpy policy through ``ei_framework.env`` and compare it with ``stateless_q``.

The policy is a linear contextual bandit shared by every robot: one weight vector per action predicts the
reward of choosing that action from the observation (the negated EI of the choice, paid at the robot's
next conflict), and the robot picks the best prediction, exploring with probability epsilon. Each
decision's (observation, action) pair waits, per robot, until ``last()`` hands that robot its reward; then
one least-mean-squares step moves the chosen action's weights towards it. This is the per-decision view of
the paper's EI learning, with the observation standing in for a state the learner does not have to
discretise.

It trains on whole runs (seeds 1000, 1001, ...) until ``--minutes`` of wall time are used (at least one
run), then plays ``--eval-seeds`` held-out seeds (0, 1, ...) with its weights still learning, as
``stateless_q`` learns during its runs. The table compares the letters placed in the measurement window
(the paper's measure), the mean EI over the window and the collisions with ``stateless_q`` and the
simulator's fixed ``original`` method on the same seeds, all three run by ``ei_framework.run`` or the
environment from the same config.

Usage: python examples/env_numpy_policy.py [--minutes 3] [--robots 20] [--eval-seeds 3]
(needs ``pip install 'ei-framework[env]'``).
"""

from __future__ import annotations

import argparse
import statistics
import time
from typing import Any

import numpy as np

import ei_framework
from ei_framework.env import raw_env


class LinearBandit:
    """Per-action linear reward predictions over the observation plus a bias, shared by all robots."""

    def __init__(self, high: np.ndarray, n_actions: int, rng: np.random.Generator) -> None:
        # Every field is bounded by the observation space; dividing by the bound keeps one learning rate
        # right for all of them (since_decision_s runs to the run's length, the others to 1).
        self.scale = 1.0 / np.maximum(np.abs(high), 1.0)
        self.weights = np.zeros((n_actions, len(high) + 1))
        self.rng = rng
        self.learning_rate = 0.01
        self.epsilon = 0.1
        self.pending: dict[str, tuple[np.ndarray, int]] = {}

    def act(self, agent: str, observation: np.ndarray, reward: float) -> int:
        """Learn from the reward of the agent's previous choice, then choose for this observation."""
        if agent in self.pending:
            features, action = self.pending[agent]
            error = reward - self.weights[action] @ features
            self.weights[action] += self.learning_rate * error * features
        features = np.append(observation * self.scale, 1.0)
        if self.rng.random() < self.epsilon:
            action = int(self.rng.integers(len(self.weights)))
        else:
            action = int(np.argmax(self.weights @ features))
        self.pending[agent] = (features, action)
        return action


def play(overrides: list[str], seed: int, policy: LinearBandit) -> dict[str, Any]:
    """One whole run through the environment; the run's results record."""
    warehouse = raw_env(overrides)
    warehouse.reset(seed=seed)
    policy.pending.clear()  # a new run: no choice awaits its reward
    for agent in warehouse.agent_iter():
        observation, reward, terminated, truncated, _ = warehouse.last()
        warehouse.step(None if terminated or truncated else policy.act(agent, observation, reward))
    return warehouse.summary()


def row(name: str, records: list[dict[str, Any]]) -> str:
    """One table row: the mean (and spread over seeds) of the measures in the results records."""

    def mean_sd(values: list[float], digits: int) -> str:
        if len(values) == 1:
            return f"{values[0]:.{digits}f}"
        return f"{statistics.fmean(values):.{digits}f} ± {statistics.stdev(values):.{digits}f}"

    letters = [r["letters_placed_window"] for r in records]
    ei = [r["learning"]["mean_cost_window"] for r in records]
    collisions = [sum(r["collisions_window"].values()) for r in records]
    return f"| {name} | {mean_sd(letters, 1)} | {mean_sd(ei, 3)} | {mean_sd(collisions, 0)} |"


def main() -> None:
    """Train within the time budget, then compare on the held-out seeds."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--minutes", type=float, default=3.0, help="wall-time budget for training")
    parser.add_argument("--robots", type=int, default=20)
    parser.add_argument("--duration", type=float, default=600.0, help="simulated seconds per run")
    parser.add_argument("--eval-seeds", type=int, default=3)
    args = parser.parse_args()
    world = [
        f"robots={args.robots}",
        f"duration={args.duration:g}",
        f"window={args.duration / 2:g}",
        "actions=paper_base",
    ]

    probe = raw_env(world)
    space = probe.observation_space("robot_0")
    policy = LinearBandit(
        space.high.astype(np.float64), probe.action_space("robot_0").n, np.random.default_rng(0)
    )
    started = time.perf_counter()
    seed = 1000
    while True:
        record = play(world, seed, policy)
        print(f"training run seed {seed}: {record['letters_placed_window']} letters in the window")
        seed += 1
        if time.perf_counter() - started > 60 * args.minutes:
            break

    seeds = list(range(args.eval_seeds))
    bandit = [play(world, s, policy) for s in seeds]
    replications = [f"seed={seeds[0]}", f"replications={len(seeds)}"]
    stateless_q = ei_framework.run([*world, *replications, "learner=stateless_q"])
    original = ei_framework.run([*world, *replications])  # the default fixed learner: action 0, original
    print()
    print(f"{args.robots} robots, {args.duration:g} s, paper_base actions, seeds {seeds[0]}..{seeds[-1]}")
    print()
    print("| learner | letters placed (window) | mean EI (window) | collisions (window) |")
    print("| --- | ---: | ---: | ---: |")
    print(row(f"numpy linear bandit via ei_framework.env ({seed - 1000} training runs)", bandit))
    print(row("stateless_q (built-in)", stateless_q))
    print(row("original (fixed method)", original))


if __name__ == "__main__":
    main()
