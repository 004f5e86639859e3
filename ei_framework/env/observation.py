"""What a robot observes at a decision: a flat float32 vector, every field bounded and named.

The fields, in order, for ``K`` nearest obstacles and the configured state features (``docs/python-api.md``
has the same table):

- ``blocked`` {0, 1}: 1 if the decision came from the stuck rule (nothing in the cone), 0 for a
  forward-cone conflict; for a robot not deciding now, its latest decision's.
- ``heading_cos``, ``heading_sin`` [-1, 1]: the heading in the map frame (x east, y north).
- ``speed`` [0, 1]: speed over the world's ``max_velocity``.
- ``carrying`` {0, 1}: whether the robot carries a bucket.
- ``task_deliver``, ``task_replenish``, ``task_store``, ``task_roam`` {0, 1}: one-hot of the task kind
  (roam between tasks, as the ``task`` state feature has it).
- ``goal_distance`` [0, 1]: centre distance to the current move goal over the map's diagonal.
- ``goal_bearing_cos``, ``goal_bearing_sin`` [-1, 1]: the goal's bearing relative to the heading (1, 0 at
  the goal).
- ``since_decision_s`` [0, duration]: seconds since the robot's previous decision (since the start before
  its first).
- per obstacle k < K, nearest first: ``obstacle<k>_distance`` [0, 1], centre distance over the cone's
  look-ahead (1 when there are fewer than k + 1); ``obstacle<k>_bearing`` [-1, 1], bearing relative to the
  heading over the cone's half-angle (0 when absent); ``obstacle<k>_robot``, ``_bucket``, ``_wall`` {0, 1},
  its kind (all 0 when absent).
- per configured state feature, in configuration order: its one-hot, ``position[0]`` .. ``position[39]``.

The cone is the kernel's conflict test with the run's motion settings: an object counts if its centre is
nearer than the look-ahead and within the half-angle of the heading; robots count unless the world lets
robots pass through each other, buckets only while the robot carries one (its own excepted) and unless
nothing interacts, walls only with ``motion.conflict_walls``. So at a cone conflict obstacle 0 is the object
the kernel stopped for.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ei_framework import _kernel
from ei_framework.api import StateView, TaskKind, wrap_angle
from ei_framework.api.learning import StateFeature

TASK_KINDS = tuple(TaskKind)
OBSTACLE_KINDS = (_kernel.ROBOT, _kernel.BUCKET, _kernel.WALL)
_OBSTACLE_FIELDS = ("distance", "bearing", "robot", "bucket", "wall")


@dataclass(frozen=True)
class ConeRule:
    """The kernel's forward-cone test as the observation applies it (map units, radians).

    Attributes:
        half_angle: Half-angle of the cone around the heading.
        lookahead: An object whose centre is nearer than this is in the cone.
        robots: Robots count (False under GoThru).
        buckets: Buckets count while the robot carries one (False when nothing interacts).
        walls: Walls count, at the perpendicular distance of the robot's centre.
        width: Map width, for the walls.
        height: Map height, for the walls.
    """

    half_angle: float
    lookahead: float
    robots: bool
    buckets: bool
    walls: bool
    width: float
    height: float

    @classmethod
    def of(cls, params: _kernel.FleetParams) -> ConeRule:
        """The rule a fleet applies."""
        return cls(
            half_angle=params.cone_half_angle,
            lookahead=params.cone_lookahead,
            robots=params.robot_interaction,
            buckets=params.bucket_interaction,
            walls=params.cone_walls,
            width=params.width,
            height=params.height,
        )


def cone_obstacles(
    rule: ConeRule,
    robot: int,
    heading: float,
    robot_xy: npt.NDArray[np.float64],
    bucket_xy: npt.NDArray[np.float64],
    carried_bucket: int,
    count: int,
    robot_z: npt.NDArray[np.complex128] | None = None,
    bucket_z: npt.NDArray[np.complex128] | None = None,
) -> list[tuple[int, float, float]]:
    """The ``count`` nearest objects in the robot's forward cone as (kind, centre distance, bearing).

    Ordered nearest first, then by kind (robot, bucket, wall) and index, as the kernel breaks ties; the
    bearing is relative to ``heading``, in [-half_angle, half_angle]. The membership test is the kernel's
    own arithmetic (d . h >= |d| cos(half_angle)), so the nearest is the object a cone conflict names.
    ``robot_xy`` and ``bucket_xy`` are C-contiguous (n, 2) float64 arrays, as the fleet's views are;
    ``robot_z`` and ``bucket_z``, if given, are the same centres as complex numbers (``FleetViews``).
    """
    x, y = float(robot_xy[robot, 0]), float(robot_xy[robot, 1])
    hx, hy = math.cos(heading), math.sin(heading)
    cos_half = math.cos(rule.half_angle)
    found: list[tuple[float, int, int, float]] = []
    groups = []
    if rule.robots:
        groups.append((_kernel.ROBOT, robot_xy, robot_z, robot))
    if rule.buckets and carried_bucket >= 0:
        groups.append((_kernel.BUCKET, bucket_xy, bucket_z, carried_bucket))
    here = complex(x, y)
    for kind, centres, z, skip in groups:
        # Each numpy call costs microseconds whatever its size, so the near objects are found in four:
        # the rows read as complex numbers, their distances, the few nearer than the look-ahead.
        if z is None:
            z = centres.view(np.complex128)[:, 0]
        near = (np.abs(z - here) < rule.lookahead).nonzero()[0]
        for j in near.tolist():
            if j == skip:
                continue
            dx, dy = float(centres[j, 0]) - x, float(centres[j, 1]) - y
            squared = dx * dx + dy * dy
            if not squared < rule.lookahead * rule.lookahead:
                continue
            distance = math.sqrt(squared)
            along = dx * hx + dy * hy if distance > 0.0 else hx
            if along >= (distance if distance > 0.0 else 1.0) * cos_half:
                bearing = wrap_angle(math.atan2(dy, dx) - heading) if distance > 0.0 else 0.0
                found.append((distance, kind, j, bearing))
    if rule.walls:
        walls = (
            (_kernel.WEST, max(x, 0.0), math.pi),
            (_kernel.EAST, max(rule.width - x, 0.0), 0.0),
            (_kernel.SOUTH, max(y, 0.0), -math.pi / 2),
            (_kernel.NORTH, max(rule.height - y, 0.0), math.pi / 2),
        )
        for index, distance, normal in walls:
            bearing = wrap_angle(normal - heading)
            if distance < rule.lookahead and abs(bearing) <= rule.half_angle:
                found.append((distance, _kernel.WALL, index, bearing))
    found.sort()
    return [(kind, distance, bearing) for distance, kind, _, bearing in found[:count]]


@dataclass(frozen=True)
class FleetViews:
    """The fleet's state arrays, fetched once: views into kernel memory, valid for the fleet's life."""

    positions: npt.NDArray[np.float64]
    velocities: npt.NDArray[np.float64]
    headings: npt.NDArray[np.float64]
    goals: npt.NDArray[np.float64]
    carrying: npt.NDArray[np.int32]
    bucket_positions: npt.NDArray[np.float64]
    robot_z: npt.NDArray[np.complex128]
    bucket_z: npt.NDArray[np.complex128]

    @classmethod
    def of(cls, fleet: _kernel.Fleet) -> FleetViews:
        """The views of ``fleet``."""
        positions, buckets = fleet.positions, fleet.bucket_positions
        return cls(
            positions,
            fleet.velocities,
            fleet.headings,
            fleet.goals,
            fleet.carrying,
            buckets,
            # (x, y) rows read as x + iy, still the kernel's memory: one subtraction and one abs give every
            # centre distance.
            positions.view(np.complex128)[:, 0],
            buckets.view(np.complex128)[:, 0],
        )


class ObservationLayout:
    """Names, bounds and the filling of the observation vector for one run's configuration."""

    def __init__(
        self,
        features: list[StateFeature],
        obstacles: int,
        rule: ConeRule,
        max_speed: float,
        duration_s: float,
    ) -> None:
        if isinstance(obstacles, bool) or not isinstance(obstacles, int) or obstacles < 0:
            raise ValueError(f"nearest_obstacles={obstacles!r} is invalid: must be an integer >= 0")
        self.features = features
        self.obstacles = obstacles
        self.rule = rule
        self.max_speed = max_speed
        self.diagonal = math.hypot(rule.width, rule.height)
        names = ["blocked", "heading_cos", "heading_sin", "speed", "carrying"]
        names += [f"task_{kind.value}" for kind in TASK_KINDS]
        names += ["goal_distance", "goal_bearing_cos", "goal_bearing_sin", "since_decision_s"]
        for k in range(obstacles):
            names += [f"obstacle{k}_{field}" for field in _OBSTACLE_FIELDS]
        for feature in features:
            names += [f"{feature.plugin_name}[{v}]" for v in range(feature.size)]
        self.names: tuple[str, ...] = tuple(names)
        low = np.zeros(len(names), dtype=np.float32)
        high = np.ones(len(names), dtype=np.float32)
        for name in ("heading_cos", "heading_sin", "goal_bearing_cos", "goal_bearing_sin"):
            low[self.names.index(name)] = -1.0
        for k in range(obstacles):
            low[self.names.index(f"obstacle{k}_bearing")] = -1.0
        high[self.names.index("since_decision_s")] = duration_s
        self.low, self.high = low, high
        self._duration_s = duration_s

    @property
    def size(self) -> int:
        """Length of the vector."""
        return len(self.names)

    def observe(
        self,
        robot: int,
        *,
        fleet: FleetViews,
        task: TaskKind | None,
        blocked: bool,
        since_decision_s: float,
        view: StateView,
    ) -> npt.NDArray[np.float32]:
        """The robot's observation now (``view`` is what the state features read)."""
        heading = float(fleet.headings[robot])
        x, y = float(fleet.positions[robot, 0]), float(fleet.positions[robot, 1])
        gx, gy = float(fleet.goals[robot, 0]) - x, float(fleet.goals[robot, 1]) - y
        carried = int(fleet.carrying[robot])
        speed = math.hypot(float(fleet.velocities[robot, 0]), float(fleet.velocities[robot, 1]))
        goal_distance = math.hypot(gx, gy)
        goal_bearing = math.atan2(gy, gx) - heading if goal_distance > 0 else 0.0
        task_index = TASK_KINDS.index(task if task is not None else TaskKind.ROAM)
        values = [
            1.0 if blocked else 0.0,
            math.cos(heading),
            math.sin(heading),
            # Only rounding can take these past their bounds (speed <= max_speed; both points lie on the map).
            min(speed / self.max_speed, 1.0),
            1.0 if carried >= 0 else 0.0,
            *(1.0 if k == task_index else 0.0 for k in range(len(TASK_KINDS))),
            min(goal_distance / self.diagonal, 1.0),
            math.cos(goal_bearing),
            math.sin(goal_bearing),
            min(max(since_decision_s, 0.0), self._duration_s),
        ]
        if self.obstacles:
            found = cone_obstacles(
                self.rule,
                robot,
                heading,
                fleet.positions,
                fleet.bucket_positions,
                carried,
                self.obstacles,
                fleet.robot_z,
                fleet.bucket_z,
            )
            half_angle = self.rule.half_angle
            for kind, distance, bearing in found:
                # The cone test is the kernel's dot product; atan2 may put a boundary object a rounding
                # error outside the half-angle.
                ratio = bearing / half_angle if half_angle > 0 else 0.0
                values += [distance / self.rule.lookahead, min(max(ratio, -1.0), 1.0)]
                values += [1.0 if kind == k else 0.0 for k in OBSTACLE_KINDS]
            values += [1.0, 0.0, 0.0, 0.0, 0.0] * (self.obstacles - len(found))
        for feature in self.features:
            one_hot = [0.0] * feature.size
            one_hot[feature.observe(robot, view)] = 1.0
            values += one_hot
        return np.array(values, dtype=np.float32)
