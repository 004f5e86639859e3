"""The simulator's own method (paper: *original*): the reference's evade behaviour, sections 7 and 9.

On a conflict the robot turns to the best gap and drives blindly for a short commitment, then keeps
re-seeking the gap and, with a per-step probability, returns to its task (waiting while its goal is
occupied). On the stuck rule it enters the same evade state without the commitment.
"""

from __future__ import annotations

from dataclasses import dataclass

from ei_framework import _kernel
from ei_framework.api import CoordinationMethod, Reflex, register_method


@register_method("original")
class Original(CoordinationMethod):
    """Reference evade; the per-step wait and exit draws are kernel motion settings (``motion.*``)."""

    @dataclass(frozen=True)
    class Params:
        """Attributes: commit_s: blind evade drive after a conflict, seconds (reference 0.25)."""

        commit_s: float = 0.25

        def validate(self) -> None:
            """Reject a negative commitment."""
            if self.commit_s < 0:
                raise ValueError(f"commit_s={self.commit_s} is invalid: must be >= 0")

    def _commit(self, trigger: int) -> float:
        return self.params.commit_s if trigger == _kernel.CONFLICT else 0.0

    def reflex(self, trigger: int) -> Reflex | None:
        """Enter the kernel's evade state, committed after a conflict, uncommitted after the stuck rule."""
        return Reflex(_kernel.REFLEX_EVADE, duration_s=self._commit(trigger))
