"""``random``: a uniformly random action at every conflict (the paper's *random* line)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from ei_framework import _kernel
from ei_framework.api import KernelQ, Learner, register_learner
from ei_plugins.learners.epsilon_greedy import epsilon_greedy_min


@register_learner("random")
class RandomChoice(Learner):
    """Uniform over the action set; learns nothing.

    It is the kernel's Q learner that always explores (epsilon 1, learning rate 0), so the kernel can run it
    without a Python round trip per conflict; the choice here draws the same two numbers from the same
    stream, so either path gives the same run.
    """

    @dataclass(frozen=True)
    class Params:
        """Random choice has no parameters."""

    random_source = _kernel.Random  # the kernel learner's stream, so either path draws the same numbers

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self._flat = [0.0] * self.actions.size

    def choose(self, robot: int, state: int) -> int:
        """A uniformly random action."""
        return epsilon_greedy_min(self._flat, 1.0, self.random)

    def update(self, robot: int, action: int, cost: float, state: int, next_state: int) -> None:
        """Nothing to learn."""

    def greedy_action(self, robot: int, state: int) -> int:
        """No action is preferred; like a table of equal values, the first one is reported."""
        return 0

    def kernel_program(self) -> KernelQ:
        """Always exploring and never learning: a uniform choice per conflict."""
        return KernelQ(multistate=False, rho=0.0, epsilon=1.0, seed=self.seed)
