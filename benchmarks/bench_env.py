"""Environment benchmark: decisions per second through ``ei_framework.env`` against the built-in learners.

Prints one markdown table per fleet size (20 and 100 robots by default), every row a whole 600-s run of the
reference world over the ``paper_base`` action set, from the same seed, timed in this one process:

* ``built-in, Python path``: ``stateless_q`` with ``use_kernel_learner=false``, every conflict decided by
  the Python learner through ``Coordinator.on_conflict`` -- the baseline of the issue's target;
* ``built-in, kernel learner``: the same learner run inside the kernel (no Python per decision), for scale;
* ``env, trivial policy``: the PettingZoo loop (``agent_iter``, ``last``, ``step``) in the usual wrappers,
  always choosing action 0, observations built at every ``last()``;
* ``env, Q learner``: the same loop with a tabular Q learner on the environment's rewards, drawing from the
  built-in learner's stream, so its run decides exactly as the Python-path row (same decisions, same
  world): its ratio is the environment's cost on the very same run;
* ``raw_env, Q learner``: the same without PettingZoo's ``OrderEnforcingWrapper``, whose attribute
  forwarding is part of the cost above.

Columns: decisions (conflicts decided); wall s (the whole call: Hydra's compose, about 0.3 s here, world
building and the run; a warm-up call first keeps imports out); decisions per wall s; wall time over the
Python path's; and, for the runs that decide the very same conflicts, the cost per decision beyond the
Python path's (the wall-time difference over the decisions). The target: an environment run with a
trivial policy takes at most 5 times the Python path's wall time at 100 robots.

Each row is timed ``--repeats`` times (default 1) and the fastest kept. The numbers are this machine's at
the moment of the run: on a shared, loaded 2-core machine they are indicative only.

Usage: python benchmarks/bench_env.py [--robots 20 100] [--duration 600] [--repeats R]
"""

from __future__ import annotations

import argparse
import os
import time
from collections.abc import Callable
from typing import Any

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import ei_framework
from ei_framework import _kernel
from ei_framework.env import env, raw_env

TARGET_RATIO = 5.0


def builtin(overrides: list[str]) -> tuple[int, float]:
    """(decisions, wall s) of an ``ei_framework.run`` replication, timed around the call."""
    started = time.perf_counter()
    record = ei_framework.run(overrides)[0]
    return record["conflicts"], time.perf_counter() - started


def through_env(
    overrides: list[str],
    seed: int,
    make_policy: Callable[[Any], Callable[[str, Any, float], int]],
    make_env: Callable[[list[str]], Any] = env,
) -> tuple[int, float]:
    """(decisions, wall s) of one run driven through the environment ``make_env`` makes."""
    started = time.perf_counter()
    warehouse = make_env(overrides)
    warehouse.reset(seed=seed)
    policy = make_policy(warehouse)
    decisions = 0
    for agent in warehouse.agent_iter():
        observation, reward, terminated, truncated, _ = warehouse.last()
        if terminated or truncated:
            warehouse.step(None)
        else:
            warehouse.step(policy(agent, observation, reward))
            decisions += 1
    return decisions, time.perf_counter() - started


def trivial(_: Any) -> Callable[[str, Any, float], int]:
    return lambda agent, observation, reward: 0


def q_learner(warehouse: Any, rho: float = 0.5, epsilon: float = 0.1) -> Callable[[str, Any, float], int]:
    """Stateless EI Q-learning on the env's rewards, drawing as stateless_q does (tests/env)."""
    n = warehouse.action_space(warehouse.agents[0]).n
    draws = _kernel.Random(warehouse.unwrapped.learner_seed)
    tables: dict[str, list[float]] = {}
    previous: dict[str, int] = {}

    def act(agent: str, observation: Any, reward: float) -> int:
        q = tables.setdefault(agent, [0.0] * n)
        if agent in previous:
            q[previous[agent]] += rho * (-reward - q[previous[agent]])
        if draws.random() < epsilon:
            action = draws.randrange(n)
        else:
            tied = [a for a, v in enumerate(q) if v == min(q)]
            action = tied[0] if len(tied) == 1 else tied[draws.randrange(len(tied))]
        previous[agent] = action
        return action

    return act


def fastest(measure: Callable[[], tuple[int, float]], repeats: int) -> tuple[int, float]:
    runs = [measure() for _ in range(repeats)]
    return min(runs, key=lambda run: run[1])


def table(robots: int, duration: float, seed: int, repeats: int) -> str:
    world = [f"robots={robots}", f"duration={duration:g}", f"window={duration / 2:g}", "actions=paper_base"]
    learner = [*world, f"seed={seed}", "learner=stateless_q"]
    rows = {
        "built-in, Python path": fastest(lambda: builtin([*learner, "use_kernel_learner=false"]), repeats),
        "built-in, kernel learner": fastest(lambda: builtin(learner), repeats),
        "env, trivial policy": fastest(lambda: through_env(world, seed, trivial), repeats),
        "env, Q learner": fastest(lambda: through_env(world, seed, q_learner), repeats),
        "raw_env, Q learner": fastest(lambda: through_env(world, seed, q_learner, raw_env), repeats),
    }
    base_decisions, base_wall = rows["built-in, Python path"]
    lines = [
        f"### {robots} robots, {duration:g} s, seed {seed}",
        "",
        "| run | decisions | wall s | decisions / wall s | wall / Python path | extra us / decision |",
        "| --- | ---: | ---: | ---: | ---: | ---: |",
    ]
    for name, (decisions, wall) in rows.items():
        # Per decision, only a run that decided the same conflicts compares: the trivial policy's world
        # evolves differently (fewer conflicts, more kernel time between them).
        same_run = decisions == base_decisions
        extra = f"{(wall - base_wall) / decisions * 1e6:+.1f}" if same_run else "-"
        rate = decisions / wall
        lines.append(
            f"| {name} | {decisions} | {wall:.2f} | {rate:,.0f} | {wall / base_wall:.2f} | {extra} |"
        )
    ratio = rows["env, trivial policy"][1] / base_wall
    verdict = "met" if ratio <= TARGET_RATIO else "NOT met"
    lines += [
        "",
        f"Target (env with a trivial policy <= {TARGET_RATIO:g} x the Python path): {verdict}, {ratio:.2f} x",
    ]
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--robots", type=int, nargs="+", default=[20, 100])
    parser.add_argument("--duration", type=float, default=600.0)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--repeats", type=int, default=1)
    args = parser.parse_args()
    # The first call imports the plugins and Hydra's config machinery: not part of any row.
    builtin(["robots=2", "duration=1", "window=1"])
    through_env(["robots=2", "duration=1", "window=1"], 0, trivial)
    for robots in args.robots:
        print(table(robots, args.duration, args.seed, args.repeats))
        print()


if __name__ == "__main__":
    main()
