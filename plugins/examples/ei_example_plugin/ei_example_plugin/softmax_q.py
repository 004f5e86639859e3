"""``softmax_q``: stateless Q-learning on the EI cost with a Boltzmann (softmax) choice.

Q(a) <- Q(a) + rho (EI - Q(a)), as ``stateless_q``; but instead of epsilon-greedy the robot picks action a
with probability proportional to exp(-Q(a) / temperature). The EI is a cost, hence the minus sign: the
smallest Q is the likeliest, and an action worse by ``temperature`` is e times less likely.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from ei_framework.api import Learner, RandomDraws, register_learner


def boltzmann_min(q: Sequence[float], temperature: float, rng: RandomDraws) -> int:
    """An index drawn with probability proportional to exp(-q[i] / temperature)."""
    smallest = min(q)
    # Shifting by the smallest cost keeps every weight in (0, 1]: no overflow for any temperature.
    weights = [math.exp((smallest - value) / temperature) for value in q]
    threshold = rng.random() * sum(weights)
    for index, weight in enumerate(weights):
        threshold -= weight
        if threshold < 0.0:
            return index
    return len(q) - 1  # only reached through rounding in the sum


@register_learner("softmax_q")
class SoftmaxQ(Learner):
    """One Q value per action and robot; Boltzmann choice over the costs, the smallest the likeliest."""

    @dataclass(frozen=True)
    class Params:
        """Attributes: rho: learning rate in [0, 1]; temperature: softness of the choice, EI units (> 0)."""

        rho: float = 0.5
        temperature: float = 0.05

        def validate(self) -> None:
            """A rate and a positive, finite temperature."""
            if not 0.0 <= self.rho <= 1.0:
                raise ValueError(f"rho={self.rho} is invalid: must be in [0, 1]")
            if not (math.isfinite(self.temperature) and self.temperature > 0.0):
                raise ValueError(f"temperature={self.temperature} is invalid: must be finite and > 0")

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        # Tables start at 0, the best EI, so every action looks good until tried.
        self.q = [[0.0] * self.actions.size for _ in range(self.n_robots)]

    def choose(self, robot: int, state: int) -> int:
        """Boltzmann choice over this robot's costs (``self.random`` is seeded from the run's seed)."""
        return boltzmann_min(self.q[robot], self.params.temperature, self.random)

    def update(self, robot: int, action: int, cost: float, state: int, next_state: int) -> None:
        """Q(a) <- Q(a) + rho (cost - Q(a))."""
        q = self.q[robot]
        q[action] += self.params.rho * (cost - q[action])

    def greedy_action(self, robot: int, state: int) -> int:
        """The smallest Q, first on ties (for the telemetry)."""
        q = self.q[robot]
        return q.index(min(q))
