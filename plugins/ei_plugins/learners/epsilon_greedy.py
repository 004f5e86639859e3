"""Epsilon-greedy choice over cost tables, shared by the Q learners.

This runs once per conflict per robot, so it works on plain Python floats: for the handful of actions
in an action set, numpy's per-call overhead would cost more than the arithmetic.
"""

from __future__ import annotations

from collections.abc import Sequence

from ei_framework.api import RandomDraws


def epsilon_greedy_min(q: Sequence[float], epsilon: float, rng: RandomDraws) -> int:
    """With probability epsilon a uniformly random index, else an index of the smallest cost.

    Ties among the smallest costs are broken uniformly at random: with all tables starting at zero,
    a fixed tie-break would make every robot try the first action first and bias the early learning.
    """
    if rng.random() < epsilon:
        return rng.randrange(len(q))
    return greedy_min(q, rng)


def greedy_min(q: Sequence[float], rng: RandomDraws | None = None) -> int:
    """An index of the smallest cost; ties at random when a generator is given, else the first."""
    smallest = min(q)
    best = [i for i, value in enumerate(q) if value == smallest]
    if rng is None or len(best) == 1:
        return best[0]
    return best[rng.randrange(len(best))]
