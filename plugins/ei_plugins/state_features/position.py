"""``position``: the cell of a regular grid over the map the robot is in (paper: a 10 x 4 grid)."""

from __future__ import annotations

from dataclasses import dataclass

from ei_framework.api import KernelPosition, StateFeature, StateView, register_state_feature


@register_state_feature("position")
class Position(StateFeature):
    """Cell index = row * x_cells + column, clamped to the map."""

    @dataclass(frozen=True)
    class Params:
        """Attributes: x_cells, y_cells: grid cells along x (width) and y (height)."""

        x_cells: int = 10
        y_cells: int = 4

        def validate(self) -> None:
            """At least one cell each way."""
            for key in ("x_cells", "y_cells"):
                if getattr(self, key) < 1:
                    raise ValueError(f"{key}={getattr(self, key)} is invalid: must be >= 1")

    @property
    def size(self) -> int:
        """Number of cells."""
        return self.params.x_cells * self.params.y_cells

    def observe(self, robot: int, view: StateView) -> int:
        """The robot's cell now."""
        x, y = view.robot_positions[robot]
        nx, ny = self.params.x_cells, self.params.y_cells
        column = min(max(int(x / self.world.map_width * nx), 0), nx - 1)
        row = min(max(int(y / self.world.map_height * ny), 0), ny - 1)
        return row * nx + column

    def kernel_feature(self) -> KernelPosition:
        """The same cells over the same map; the kernel reads its own positions."""
        p = self.params
        return KernelPosition(p.x_cells, p.y_cells, self.world.map_width, self.world.map_height)
