"""``multistate_q``: Q-learning over states (paper section 4.3).

Q(s,a) <- Q(s,a) + rho (R + gamma min_a' Q(s',a') - Q(s,a)), epsilon-greedy on the smallest Q. The state is
the combination of the configured state features (``state=[position,heading]``); s is the state at the
previous conflict and s' the state at the current one.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from ei_framework import _kernel
from ei_framework.api import KernelQ, Learner, register_learner
from ei_plugins.learners.epsilon_greedy import epsilon_greedy_min, greedy_min
from ei_plugins.learners.stateless_q import QParams


@register_learner("multistate_q")
class MultiStateQ(Learner):
    """A Q table per robot over (state, action)."""

    @dataclass(frozen=True)
    class Params(QParams):
        """Attributes: rho, epsilon as for stateless_q; gamma: discount (paper: 0.5, 0.1, 0.7)."""

        gamma: float = 0.7

        def validate(self) -> None:
            """All three are rates in [0, 1]."""
            super().validate()
            if not 0.0 <= self.gamma <= 1.0:
                raise ValueError(f"gamma={self.gamma} is invalid: must be in [0, 1]")

    # The kernel backend's stream, as for stateless_q: both paths draw the same numbers.
    random_source = _kernel.Random

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        # Rows are created on first visit: most (state, robot) pairs of a large state space never occur.
        self.q: list[dict[int, list[float]]] = [{} for _ in range(self.n_robots)]

    def _row(self, robot: int, state: int) -> list[float]:
        row = self.q[robot].get(state)
        if row is None:
            row = self.q[robot][state] = [0.0] * self.actions.size
        return row

    uses_state = True  # the state selects the table row

    def choose(self, robot: int, state: int) -> int:
        """Epsilon-greedy on the smallest Q of the current state."""
        return epsilon_greedy_min(self._row(robot, state), self.params.epsilon, self.random)

    def update(self, robot: int, action: int, cost: float, state: int, next_state: int) -> None:
        """One Q-learning backup with the smallest next-state Q (costs are minimised)."""
        row = self._row(robot, state)
        target = cost + self.params.gamma * min(self._row(robot, next_state))
        row[action] += self.params.rho * (target - row[action])

    def greedy_action(self, robot: int, state: int) -> int:
        """The smallest Q of the state (first on ties)."""
        return greedy_min(self._row(robot, state))

    def kernel_program(self) -> KernelQ:
        """Exactly this rule and choice, so the kernel may run it (this class stays the reference)."""
        p = self.params
        return KernelQ(multistate=True, rho=p.rho, epsilon=p.epsilon, gamma=p.gamma, seed=self.seed)
