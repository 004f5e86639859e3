"""``random``: a uniformly random action at every conflict (the paper's *random* line)."""

from __future__ import annotations

from dataclasses import dataclass

from ei_framework.api import Learner, register_learner


@register_learner("random")
class RandomChoice(Learner):
    """Uniform over the action set; learns nothing."""

    @dataclass(frozen=True)
    class Params:
        """Random choice has no parameters."""

    def choose(self, robot: int, state: int) -> int:
        """A uniformly random action."""
        return int(self.rng.integers(self.actions.size))

    def update(self, robot: int, action: int, cost: float, state: int, next_state: int) -> None:
        """Nothing to learn."""
