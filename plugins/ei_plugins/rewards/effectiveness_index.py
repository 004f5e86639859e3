"""The Effectiveness Index (paper eq. 1): EI = I_a / (I_a + I_p), from the robot's own intervals only.

I_a is the time spent coordinating (from the conflict until the manoeuvre ended and the task resumed),
I_p the time on task afterwards, until the next conflict. A method that resolves quickly but lands the
robot in the next conflict at once scores badly; one that takes long but buys a long undisturbed stretch
scores well. It is a cost: lower is better.

Edge cases: when both intervals are zero (an instant answer followed by an instant new conflict) the
method bought no task time at all, so EI = 1, the worst value; EI is 0 only when I_a = 0 and I_p > 0.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ei_framework.api import KernelReward, Reward, register_reward


@register_reward("ei")
class EffectivenessIndex(Reward):
    """EI = I_a / (I_a + I_p), in [0, 1]."""

    @dataclass(frozen=True)
    class Params:
        """EI has no parameters."""

    def cost(self, active_s: float, passive_s: float) -> float:
        """Paper eq. 1, with EI = 1 when both intervals are empty."""
        if active_s < 0 or passive_s < 0:
            raise ValueError(f"intervals must be >= 0, got active {active_s} s and passive {passive_s} s")
        total = active_s + passive_s
        return 1.0 if total == 0 else active_s / total

    def costs(
        self, active_s: npt.NDArray[np.float64], passive_s: npt.NDArray[np.float64]
    ) -> npt.NDArray[np.float64]:
        """``cost`` for arrays: the same IEEE division per element, so the same numbers."""
        if np.any(active_s < 0) or np.any(passive_s < 0):
            bad = int(np.flatnonzero((active_s < 0) | (passive_s < 0))[0])
            self.cost(float(active_s[bad]), float(passive_s[bad]))  # raises with the offending pair
        total = active_s + passive_s
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.where(total == 0, 1.0, active_s / np.where(total == 0, 1.0, total))

    def kernel_reward(self) -> KernelReward:
        """The kernel computes this same formula, edge case included."""
        return KernelReward.EFFECTIVENESS_INDEX
