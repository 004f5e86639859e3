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
    """Reference evade; its commitment (unless commit_s is given) and draws are the world's (``motion.*``)."""

    @dataclass(frozen=True)
    class Params:
        """Attributes: commit_s: blind evade drive after a conflict, seconds; unset, the world's own.

        The commitment is the world's driver's, not a choice of the method: the simple example commits
        0.25 s, the greedy world's driver the time to cover one radius (about 0.037 s). Left unset, the
        method takes the world's (``motion.conflict_commit_s``), so ``method=original`` is the reference's
        behaviour in either world, also as a member of a learner's action set.
        """

        commit_s: float | None = None

        def validate(self) -> None:
            """Reject a negative commitment."""
            if self.commit_s is not None and self.commit_s < 0:
                raise ValueError(f"commit_s={self.commit_s} is invalid: must be >= 0")

    def _commit(self, trigger: int) -> float:
        if trigger != _kernel.CONFLICT:
            return 0.0
        return self.params.commit_s if self.params.commit_s is not None else self.fleet.params.conflict_commit

    def reflex(self, trigger: int) -> Reflex | None:
        """Enter the kernel's evade state, committed after a conflict, uncommitted after the stuck rule."""
        return Reflex(_kernel.REFLEX_EVADE, duration_s=self._commit(trigger))
