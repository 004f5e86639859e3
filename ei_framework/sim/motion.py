"""Motion-controller constants of the reference (sections 3, 7, 9) and their translation to kernel params.

They are separate from the world config because they describe how robots drive, not what the warehouse
holds; a researcher sweeping the evade probabilities should not have to touch the warehouse.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from typing import Any

import numpy as np

from ei_framework import _kernel
from ei_framework.api.errors import ConfigError
from ei_framework.world.config import WorldConfig

RADIUS_COMMIT = "radius"
"""``motion.conflict_commit_s`` for the greedy world's driver: commit for the time to cover one radius."""


@dataclass(frozen=True)
class MotionConfig:
    """How robots drive, detect conflicts and evade.

    Attributes:
        cone_half_angle_rad: Half-angle of the forward conflict cone (reference: pi/4 + 0.5).
        lookahead_radii: Conflict distance in robot radii (reference: 3, i.e. 12 map units).
        evade_radius_radii: Gap-seeking neighbourhood in robot radii (reference: 3).
        evade_wait_probability: Per evade evaluation, chance to keep waiting while the goal is occupied.
        evade_exit_probability: Per evade evaluation, chance to leave evade once it may.
        reference_dt_s: With a fixed ``dt``, the step the probabilities above are defined at (the
            reference's 1/60 s): they are rescaled so that their per-second effect does not depend on dt.
        stuck_evaluations: Move evaluations in a row at speed 0 tolerated before the stuck rule fires
            (reference 3); the count is the robot's and only motion resets it.
        cruise_estimate_quirk: Reproduce the reference's braking-point estimate bug.
        float_velocity_quirk: Reproduce the reference's single-precision arithmetic of motion (only with
            ``dt=reference``): headings, target velocities and velocities rounded as it rounds them, the
            end of an acceleration fixed when the target changes, and step bounds in single precision. A
            braking can then end a hair short of rest, so the robot is not yet at rest and creeps on; and
            every step is at its minimum while some robot cruises at full speed along a heading whose
            rounded velocity exceeds the limit.
        quadtree_wait_quirk: Reproduce the reference's evade wait test, which asks its quadtree whether the
            goal is occupied and so sees only the robots and buckets filed in leaves near the waiting robot;
            false tests every disc.
        south_wall_quirk: Reproduce the reference's y = 0 wall bearing of 3*pi/2 in gap seeking.
        conflict_walls: Count walls in the conflict test (the reference does not).
        conflict_commit_s: The world's own commitment after a conflict, what ``original`` commits unless
            its ``commit_s`` is given: seconds (the simple example's 0.25), or ``"radius"`` for the time to
            cover one robot radius from top speed, (sqrt(2 a r + v^2) - v) / (2 a) (the greedy world's
            driver), worked out from the world's acceleration, speed and radius so that it follows them.

    The greedy world's driver (``docs/greedy-world.md`` sections 5-6; ``conf/motion/greedy.yaml``) changes
    the move controller's rules; the defaults are the simple example's:

        arrival_first: Test arrival (at rest on the target) before the conflict test and the stuck rule.
        commitment_evade_test_only: During a commitment, moving or not, run only the evade test.
        evade_test_needs_sight: Run the conflict test and the stuck rule only with something within the
            look-ahead radius.
        lookahead_floor_radii: The look-ahead radius is at least this many robot radii (simple 3, driver 2.3).
        horizon_floor_s: The look-ahead horizon is at least this, seconds (simple 0.001, driver 0.05).
        stale_horizon_quirk: With nothing pending the horizon is the last one computed (the NaN path).
        scaled_cruise_estimate: The cruise commitment estimate uses the frustrated acceleration and a goal
            shortened by the arrival tolerance.
        evade_renews_commitment: Evade commits anew, for the time to cover a radius, at each step it drives.
        evade_exit_resnaps: Leaving evade snaps the robot's current waypoint to the nearest (waypoint worlds).
        walls_alone_make_gap: Gap seeking turns for walls alone, with no robot or bucket near.
    """

    cone_half_angle_rad: float = math.pi / 4 + 0.5
    lookahead_radii: float = 3.0
    evade_radius_radii: float = 3.0
    evade_wait_probability: float = 0.7
    evade_exit_probability: float = 0.5
    reference_dt_s: float = 1.0 / 60.0
    stuck_evaluations: int = 3
    cruise_estimate_quirk: bool = True
    float_velocity_quirk: bool = True
    quadtree_wait_quirk: bool = True
    south_wall_quirk: bool = True
    conflict_walls: bool = False
    conflict_commit_s: float | str = 0.25
    arrival_first: bool = False
    commitment_evade_test_only: bool = False
    evade_test_needs_sight: bool = False
    lookahead_floor_radii: float = 3.0
    horizon_floor_s: float = 0.001
    stale_horizon_quirk: bool = False
    scaled_cruise_estimate: bool = False
    evade_renews_commitment: bool = False
    evade_exit_resnaps: bool = False
    walls_alone_make_gap: bool = False

    @classmethod
    def from_mapping(cls, values: dict[str, Any]) -> MotionConfig:
        """Build from a config mapping; a misspelt key fails, naming the allowed keys."""
        known = {f.name for f in fields(cls)}
        for key in values:
            if key not in known:
                raise ConfigError(f"motion.{key}: unknown key; allowed keys are {sorted(known)}")
        config = cls(**values)
        config.validate()
        return config

    def validate(self) -> None:
        """Reject impossible values, naming the key and its allowed range.

        Types first: a string such as "false" is truthy and would switch a quirk on, a count of 1.5 is no
        count, and a number that is not finite has no meaning here.
        """
        for field in fields(self):
            value = getattr(self, field.name)
            if field.name == "conflict_commit_s":
                ok = value == RADIUS_COMMIT or (_is_finite_number(value) and value >= 0.0)
                allowed = f"a finite number >= 0 (seconds) or {RADIUS_COMMIT!r}"
            elif field.type in ("bool", bool):
                ok, allowed = isinstance(value, bool), "true or false"
            elif field.type in ("int", int):
                ok, allowed = isinstance(value, int) and not isinstance(value, bool), "an integer"
            else:
                ok, allowed = _is_finite_number(value), "a finite number"
            if not ok:
                raise ConfigError(f"motion.{field.name}={value!r} is invalid: must be {allowed}")
        checks = [
            ("cone_half_angle_rad", 0.0 <= self.cone_half_angle_rad <= math.pi, "[0, pi]"),
            ("lookahead_radii", self.lookahead_radii >= 0.0, ">= 0"),
            ("evade_radius_radii", self.evade_radius_radii > 0.0, "> 0"),
            ("evade_wait_probability", 0.0 <= self.evade_wait_probability <= 1.0, "[0, 1]"),
            ("evade_exit_probability", 0.0 < self.evade_exit_probability <= 1.0, "(0, 1]"),
            ("reference_dt_s", self.reference_dt_s > 0.0, "> 0"),
            ("stuck_evaluations", self.stuck_evaluations >= 0, ">= 0"),
            ("lookahead_floor_radii", self.lookahead_floor_radii >= 0.0, ">= 0"),
            ("horizon_floor_s", self.horizon_floor_s >= 0.0, ">= 0"),
        ]
        for key, ok, allowed in checks:
            if not ok:
                raise ConfigError(f"motion.{key}={getattr(self, key)!r} is invalid: must be {allowed}")


def _is_finite_number(value: object) -> bool:
    """A YAML number that means something here: not a bool (YAML's true is an int), not inf or nan."""
    return isinstance(value, int | float) and not isinstance(value, bool) and math.isfinite(value)


def conflict_commit(world: WorldConfig, motion: MotionConfig) -> float:
    """The world's commitment after a conflict, seconds (``MotionConfig.conflict_commit_s``)."""
    if motion.conflict_commit_s == RADIUS_COMMIT:
        a, v = world.max_acceleration, world.max_velocity
        return (math.sqrt(2.0 * a * world.robot_radius + v * v) - v) / (2.0 * a)
    return float(motion.conflict_commit_s)


def fleet_params(
    world: WorldConfig, motion: MotionConfig, *, dt: float | None, seed: int
) -> _kernel.FleetParams:
    """Kernel parameters for one run; the single place where config names meet kernel names.

    ``dt`` None selects the reference's time advance, whose bounds the reference derives from the world:
    a step is at least the time to cover a third of the tolerance at full speed and at most the time to
    cover 0.9 of a robot diameter (so that no robot tunnels through another).
    """
    params = _kernel.FleetParams()
    params.width = world.map_width
    params.height = world.map_height
    params.reference_steps = dt is None
    params.min_step = world.tolerance / 3.0 / world.max_velocity
    params.max_step = 1.8 * world.robot_radius / world.max_velocity
    if motion.float_velocity_quirk:
        # The reference computes both bounds in single precision, and its step lengths decide whether a
        # braking ends at rest (see MotionConfig.float_velocity_quirk).
        f = np.float32
        params.min_step = float(f(world.tolerance) / f(3.0) / f(world.max_velocity))
        params.max_step = float(f(1.8) * f(world.robot_radius) / f(world.max_velocity))
    if dt is not None:
        params.dt = dt
    params.max_speed = world.max_velocity
    params.max_accel = world.max_acceleration
    params.collision_penalty = world.collision_penalty_time
    params.arrival_tolerance = world.tolerance / 3.0
    params.cone_half_angle = motion.cone_half_angle_rad
    params.cone_lookahead = motion.lookahead_radii * world.robot_radius
    params.cone_walls = motion.conflict_walls
    params.evade_radius = motion.evade_radius_radii * world.robot_radius
    params.south_wall_quirk = motion.south_wall_quirk
    params.evade_wait_probability = motion.evade_wait_probability
    params.evade_exit_probability = motion.evade_exit_probability
    params.reference_dt = motion.reference_dt_s
    params.conflict_commit = conflict_commit(world, motion)
    params.stuck_evaluations = motion.stuck_evaluations
    params.cruise_estimate_quirk = motion.cruise_estimate_quirk
    params.float_velocity_quirk = motion.float_velocity_quirk
    params.quadtree_wait_quirk = motion.quadtree_wait_quirk
    params.robot_interaction = not (world.gothru or world.no_interaction)
    params.bucket_interaction = not world.no_interaction
    params.arrival_first = motion.arrival_first
    params.commitment_evade_test_only = motion.commitment_evade_test_only
    params.evade_test_needs_sight = motion.evade_test_needs_sight
    params.lookahead_floor_radii = motion.lookahead_floor_radii
    params.horizon_floor = motion.horizon_floor_s
    params.stale_horizon_quirk = motion.stale_horizon_quirk
    params.scaled_cruise_estimate = motion.scaled_cruise_estimate
    params.evade_renews_commitment = motion.evade_renews_commitment
    params.evade_exit_resnaps = motion.evade_exit_resnaps
    params.walls_alone_make_gap = motion.walls_alone_make_gap
    params.seed = seed
    return params
