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
from ei_framework.api.learning import StateFeature
from ei_framework.sim.tasks import TaskKind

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


def wrap_angle(angle: float) -> float:
    """``angle`` wrapped to (-pi, pi]."""
    wrapped = math.remainder(angle, 2 * math.pi)
    return math.pi if wrapped == -math.pi else wrapped


def cone_obstacles(
    rule: ConeRule,
    robot: int,
    heading: float,
    robot_xy: npt.NDArray[np.float64],
    bucket_xy: npt.NDArray[np.float64],
    carried_bucket: int,
    count: int,
) -> list[tuple[int, float, float]]:
    """The ``count`` nearest objects in the robot's forward cone as (kind, centre distance, bearing).

    Ordered nearest first, then by kind (robot, bucket, wall) and index, as the kernel breaks ties; the
    bearing is relative to ``heading``, in [-half_angle, half_angle]. The membership test is the kernel's
    own arithmetic (d . h >= |d| cos(half_angle)), so the nearest is the object a cone conflict names.
    """
    p = robot_xy[robot]
    direction = np.array([math.cos(heading), math.sin(heading)])
    cos_half = math.cos(rule.half_angle)
    candidates: list[tuple[float, int, int, tuple[float, float]]] = []
    groups = []
    if rule.robots:
        groups.append((_kernel.ROBOT, robot_xy, robot))
    if rule.buckets and carried_bucket >= 0:
        groups.append((_kernel.BUCKET, bucket_xy, carried_bucket))
    for kind, centres, skip in groups:
        d = centres - p
        squared = d[:, 0] * d[:, 0] + d[:, 1] * d[:, 1]
        near = np.flatnonzero(squared < rule.lookahead * rule.lookahead)
        for j in near.tolist():
            if j == skip:
                continue
            distance = math.sqrt(float(squared[j]))
            along = float(d[j] @ direction) if distance > 0.0 else float(direction[0])
            if along >= (distance if distance > 0.0 else 1.0) * cos_half:
                candidates.append((distance, kind, j, (float(d[j, 0]), float(d[j, 1]))))
    found = [
        (distance, kind, j, wrap_angle(math.atan2(v[1], v[0]) - heading) if distance > 0 else 0.0)
        for distance, kind, j, v in candidates
    ]
    if rule.walls:
        x, y = float(p[0]), float(p[1])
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
    found.sort(key=lambda item: (item[0], item[1], item[2]))
    return [(kind, distance, bearing) for distance, kind, _, bearing in found[:count]]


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
        self._feature_start = len(names)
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
        fleet: _kernel.Fleet,
        task: TaskKind | None,
        blocked: bool,
        since_decision_s: float,
        view: object,
    ) -> npt.NDArray[np.float32]:
        """The robot's observation now (``view`` is what the state features read, the simulation)."""
        out = np.zeros(self.size, dtype=np.float32)
        heading = float(fleet.headings[robot])
        x, y = fleet.positions[robot]
        vx, vy = fleet.velocities[robot]
        gx, gy = fleet.goals[robot]
        carried = int(fleet.carrying[robot])
        out[0] = 1.0 if blocked else 0.0
        out[1] = math.cos(heading)
        out[2] = math.sin(heading)
        # Only rounding can take these past their bounds (speed <= max_speed; both points lie on the map).
        out[3] = min(math.hypot(vx, vy) / self.max_speed, 1.0)
        out[4] = 1.0 if carried >= 0 else 0.0
        out[5 + TASK_KINDS.index(task if task is not None else TaskKind.ROAM)] = 1.0
        at = 5 + len(TASK_KINDS)
        goal_distance = math.hypot(gx - x, gy - y)
        goal_bearing = math.atan2(gy - y, gx - x) - heading if goal_distance > 0 else 0.0
        out[at] = min(goal_distance / self.diagonal, 1.0)
        out[at + 1] = math.cos(goal_bearing)
        out[at + 2] = math.sin(goal_bearing)
        out[at + 3] = min(max(since_decision_s, 0.0), self._duration_s)
        at += 4
        if self.obstacles:
            found = cone_obstacles(
                self.rule, robot, heading, fleet.positions, fleet.bucket_positions, carried, self.obstacles
            )
            for k in range(self.obstacles):
                slot = at + k * len(_OBSTACLE_FIELDS)
                if k < len(found):
                    kind, distance, bearing = found[k]
                    out[slot] = distance / self.rule.lookahead
                    # The cone test is the kernel's dot product; atan2 may put a boundary object a rounding
                    # error outside the half-angle.
                    ratio = bearing / self.rule.half_angle if self.rule.half_angle > 0 else 0.0
                    out[slot + 1] = min(max(ratio, -1.0), 1.0)
                    out[slot + 2 + OBSTACLE_KINDS.index(kind)] = 1.0
                else:
                    out[slot] = 1.0
        at = self._feature_start
        for feature in self.features:
            out[at + feature.observe(robot, view)] = 1.0
            at += feature.size
        return out
