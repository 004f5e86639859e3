"""*Dynamic window* (Fox, Burgard and Thrun; paper section 2), held for a fixed time.

At a conflict the robot asks the kernel's dynamic-window evaluation for the best velocity it can reach
within ``window_s`` that touches nothing for ``horizon_s`` (obstacles extrapolated at their current
velocities), scored by progress to its task goal, clearance and speed; it then drives that velocity for
``duration_ms`` and resumes its task. If every candidate collides (already touching, boxed in) it holds
still for the duration instead. A blocked robot does the same: the evaluation needs no obstacle.

Obstacles are what the robot's motion can actually hit: other robots (unless robots do not interact,
GoThru), and while it carries a bucket, every other bucket, stored (at rest) or carried (at its
carrier's velocity). Only those whose surfaces are near enough to matter within the horizon are passed
(see :meth:`DynamicWindow.relevance_gap`), so the answer equals that of passing all of them.

There is no kernel reflex: the kernel has none for this evaluation.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

import numpy as np
import numpy.typing as npt

from ei_framework import _kernel
from ei_framework.api import Conflict, CoordinationMethod, register_method
from ei_plugins.methods._timed import check_duration_ms, ms_label


@register_method("dynamic_window")
class DynamicWindow(CoordinationMethod):
    """Drive the kernel's dynamic-window choice for ``duration_ms``; hold if there is none."""

    @dataclass(frozen=True)
    class Params:
        """Attributes.

        duration_ms: How long to drive the chosen velocity, milliseconds.
        window_s: Reachable velocities are those within max_accel * window_s of the current one, seconds.
        horizon_s: Candidates are checked for collisions this far ahead, seconds.
        headings: Candidate headings, evenly spaced over the circle.
        speeds: Candidate non-zero speeds per heading, evenly spaced up to the top speed.
        weight_goal: Weight of heading towards the task goal.
        weight_clearance: Weight of the smallest gap to obstacles and walls over the horizon.
        weight_speed: Weight of speed.
        clearance_cap: Gap beyond which clearance earns nothing more, map units.
        """

        duration_ms: float = 200.0
        window_s: float = 0.25
        horizon_s: float = 1.0
        headings: int = 32
        speeds: int = 5
        weight_goal: float = 1.0
        weight_clearance: float = 1.0
        weight_speed: float = 0.5
        clearance_cap: float = 24.0

        def validate(self) -> None:
            """Reject values the evaluation cannot use."""
            check_duration_ms(self.duration_ms)
            for key in ("window_s", "horizon_s", "clearance_cap"):
                value = getattr(self, key)
                if not (math.isfinite(value) and value > 0.0):
                    raise ValueError(f"{key}={value} is invalid: must be finite and > 0")
            for key in ("headings", "speeds"):
                if getattr(self, key) < 1:
                    raise ValueError(f"{key}={getattr(self, key)} is invalid: must be >= 1")
            limit = _kernel.DYNAMIC_WINDOW_MAX_CANDIDATES
            if self.headings * self.speeds > limit:
                raise ValueError(
                    f"headings={self.headings} with speeds={self.speeds} is invalid: headings x speeds must "
                    f"be at most {limit} candidates (each is tested against every obstacle at every conflict)"
                )
            for f in fields(self):
                if f.name.startswith("weight_") and not math.isfinite(getattr(self, f.name)):
                    raise ValueError(f"{f.name}={getattr(self, f.name)} is invalid: must be finite")

    def __init__(self, params: Params, fleet: _kernel.Fleet, rng: np.random.Generator) -> None:
        super().__init__(params, fleet, rng)
        fp = fleet.params
        # Built once: the map, and the kernel's options (the method's parameters with the fleet's limits).
        self.map = _kernel.MapRect(fp.width, fp.height)
        self.window_params = _kernel.DynamicWindowParams(
            max_speed=fp.max_speed,
            max_accel=fp.max_accel,
            window=params.window_s,
            horizon=params.horizon_s,
            headings=params.headings,
            speeds=params.speeds,
            weight_goal=params.weight_goal,
            weight_clearance=params.weight_clearance,
            weight_speed=params.weight_speed,
            clearance_cap=params.clearance_cap,
        )

    def relevance_gap(self) -> float:
        """Surface gap beyond which an obstacle cannot change the choice, map units.

        Within the horizon the robot and an obstacle (both at most top speed) close at most
        2 * max_speed * horizon_s; clearance counts only up to clearance_cap. Anything farther can neither
        collide with a candidate nor lower its clearance score.
        """
        return 2.0 * self.fleet.params.max_speed * self.params.horizon_s + self.params.clearance_cap

    def obstacles(
        self, robot: int, radius: float
    ) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64], npt.NDArray[np.float64]]:
        """(centres, velocities, radii) of the discs near enough to ``robot`` to matter."""
        fleet = self.fleet
        params = fleet.params
        x, y = fleet.positions[robot]
        gap = self.relevance_gap()
        parts: list[tuple[npt.NDArray[np.float64], npt.NDArray[np.float64], npt.NDArray[np.float64]]] = []
        if params.robot_interaction:
            robots = _kernel.Discs(fleet.positions, fleet.robot_radii)
            query = _kernel.NeighbourQuery((x, y), radius, gap, robot)
            near = _kernel.neighbours_of(robots, self.map, query)
            parts.append((fleet.positions[near], fleet.velocities[near], fleet.robot_radii[near]))
        carried = int(fleet.carrying[robot])
        if carried >= 0 and params.bucket_interaction and fleet.bucket_count > 0:
            buckets = _kernel.Discs(fleet.bucket_positions, fleet.bucket_radii)
            query = _kernel.NeighbourQuery((x, y), radius, gap, carried)
            near = _kernel.neighbours_of(buckets, self.map, query)
            carriers = fleet.bucket_carriers[near]
            velocities = np.where(
                (carriers >= 0)[:, None], fleet.velocities[np.maximum(carriers, 0)], 0.0
            ).reshape(-1, 2)
            parts.append((fleet.bucket_positions[near], velocities, fleet.bucket_radii[near]))
        if not parts:
            return np.zeros((0, 2)), np.zeros((0, 2)), np.zeros(0)
        return (
            np.ascontiguousarray(np.concatenate([p[0] for p in parts])),
            np.ascontiguousarray(np.concatenate([p[1] for p in parts])),
            np.ascontiguousarray(np.concatenate([p[2] for p in parts])),
        )

    def footprint(self, robot: int) -> float:
        """Radius of the disc the robot sweeps: its own, or while carrying, one covering its bucket too."""
        fleet = self.fleet
        radius = float(fleet.robot_radii[robot])
        carried = int(fleet.carrying[robot])
        if carried >= 0:
            offset = float(np.hypot(*(fleet.bucket_positions[carried] - fleet.positions[robot])))
            radius = max(radius, offset + float(fleet.bucket_radii[carried]))
        return radius

    def respond(self, conflict: Conflict) -> None:
        """Evaluate the window and drive its best velocity, or hold when every candidate collides."""
        fleet = self.fleet
        robot = conflict.robot
        duration_s = self.params.duration_ms / 1000.0
        radius = self.footprint(robot)
        centres, velocities, radii = self.obstacles(robot, radius)
        position, velocity, goal = fleet.positions[robot], fleet.velocities[robot], fleet.goals[robot]
        best = _kernel.evaluate_dynamic_window(
            _kernel.DynamicWindowRobot(
                (float(position[0]), float(position[1])),
                (float(velocity[0]), float(velocity[1])),
                radius,
                (float(goal[0]), float(goal[1])),
            ),
            _kernel.MovingDiscs(centres, velocities, radii),
            self.map,
            self.window_params,
        )
        if best.found:
            fleet.begin_drive(robot, best.heading, best.speed, duration_s)
        else:
            fleet.begin_hold(robot, duration_s)

    def describe(self) -> str:
        """E.g. ``dynamic_window(200ms)``."""
        return f"dynamic_window({ms_label(self.params.duration_ms)})"
