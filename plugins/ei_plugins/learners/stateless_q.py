"""``stateless_q``: single-state Q-learning with the EI cost (paper section 3).

Q(a) <- Q(a) + rho (R - Q(a)); epsilon-greedy on the smallest Q. Tables start at 0, the best possible
EI, so every untried action looks attractive until tried once (optimism in the face of uncertainty).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from ei_framework import _kernel
from ei_framework.api import KernelQ, Learner, register_learner
from ei_plugins.learners.epsilon_greedy import epsilon_greedy_min, greedy_min


@dataclass(frozen=True)
class QParams:
    """Attributes: rho: learning rate; epsilon: exploration probability (paper: 0.5 and 0.1)."""

    rho: float = 0.5
    epsilon: float = 0.1

    def validate(self) -> None:
        """Both are rates in [0, 1]."""
        for key in ("rho", "epsilon"):
            value = getattr(self, key)
            if not 0.0 <= value <= 1.0:
                raise ValueError(f"{key}={value} is invalid: must be in [0, 1]")


@register_learner("stateless_q")
class StatelessQ(Learner):
    """One Q value per action and robot (plain lists: read and written once per conflict)."""

    Params = QParams
    # The kernel backend's own stream: deciding here or in the kernel then draws the same numbers, so
    # use_kernel_learner changes the speed of a run, never its results.
    random_source = _kernel.Random

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self.q = [[0.0] * self.actions.size for _ in range(self.n_robots)]

    def choose(self, robot: int, state: int) -> int:
        """Epsilon-greedy on the smallest Q."""
        return epsilon_greedy_min(self.q[robot], self.params.epsilon, self.random)

    def update(self, robot: int, action: int, cost: float, state: int, next_state: int) -> None:
        """Q(a) <- Q(a) + rho (cost - Q(a))."""
        q = self.q[robot]
        q[action] += self.params.rho * (cost - q[action])

    def greedy_action(self, robot: int, state: int) -> int:
        """The smallest Q (first on ties, so telemetry is reproducible)."""
        return greedy_min(self.q[robot])

    def kernel_program(self) -> KernelQ:
        """Exactly this rule and choice, so the kernel may run it (this class stays the reference)."""
        return KernelQ(multistate=False, rho=self.params.rho, epsilon=self.params.epsilon, seed=self.seed)
