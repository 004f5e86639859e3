"""``fixed``: always the same action (a single coordination method, as the simulator's own)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from ei_framework.api import ConfigError, Learner, register_learner


@register_learner("fixed")
class Fixed(Learner):
    """Always ``action`` (index into the action set; with ``method=...`` the set holds just that method)."""

    @dataclass(frozen=True)
    class Params:
        """Attributes: action: index of the action to use, 0-based."""

        action: int = 0

        def validate(self) -> None:
            """Reject a negative index (the upper bound is checked against the action set)."""
            if self.action < 0:
                raise ValueError(f"action={self.action} is invalid: must be >= 0")

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        if self.params.action >= self.actions.size:
            # Only here is the action set known; a ConfigError still reaches ei-run as a config mistake.
            raise ConfigError(
                f"learner.action={self.params.action} is invalid: the action set has {self.actions.size} "
                f"action(s) ({', '.join(self.actions.labels)}), so it must be < {self.actions.size}"
            )

    @property
    def constant_action(self) -> int | None:
        """Always the configured action."""
        return int(self.params.action)

    def choose(self, robot: int, state: int) -> int:
        """The configured action."""
        return int(self.params.action)

    def update(self, robot: int, action: int, cost: float, state: int, next_state: int) -> None:
        """Nothing to learn."""
