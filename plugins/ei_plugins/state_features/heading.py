"""``heading``: the robot's heading in equal angular bins (paper: 40 directions)."""

from __future__ import annotations

import math
from dataclasses import dataclass

from ei_framework.api import KernelHeading, StateFeature, StateView, register_state_feature


@register_state_feature("heading")
class Heading(StateFeature):
    """Bin 0 starts at heading -pi; bins are 2 pi / bins wide."""

    @dataclass(frozen=True)
    class Params:
        """Attributes: bins: number of heading bins."""

        bins: int = 40

        def validate(self) -> None:
            """At least one bin."""
            if self.bins < 1:
                raise ValueError(f"bins={self.bins} is invalid: must be >= 1")

    @property
    def size(self) -> int:
        """Number of bins."""
        return self.params.bins

    def observe(self, robot: int, view: StateView) -> int:
        """The bin of the robot's heading, wrapped to [-pi, pi)."""
        heading = float(view.robot_headings[robot])
        fraction = ((heading + math.pi) % (2 * math.pi)) / (2 * math.pi)
        return min(int(fraction * self.params.bins), self.params.bins - 1)

    def kernel_feature(self) -> KernelHeading:
        """The same bins; the kernel reads its own headings."""
        return KernelHeading(self.params.bins)
