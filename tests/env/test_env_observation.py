"""The observation vector: hand-placed cone scenes, and every field against the kernel's own state."""

from __future__ import annotations

import math

import numpy as np
import pytest

pytest.importorskip("pettingzoo")

from ei_framework import _kernel
from ei_framework.env import raw_env
from ei_framework.env.observation import ConeRule, cone_obstacles

HALF_ANGLE = math.pi / 4 + 0.5  # the reference's cone: about 73.6 degrees each side
RULE = ConeRule(HALF_ANGLE, 12.0, robots=True, buckets=True, walls=False, width=100.0, height=150.0)


def scene(robots, buckets=((0.0, 0.0),)):
    return np.array(robots, dtype=np.float64), np.array(buckets, dtype=np.float64)


def test_cone_keeps_objects_nearer_than_the_lookahead_within_the_half_angle_nearest_first():
    robots, buckets = scene(
        [
            (50.0, 50.0),  # 0: the observer, heading east
            (58.0, 50.0),  # 1: ahead, 8 away
            (55.0, 55.0),  # 2: 45 degrees left, 7.07 away
            (40.0, 50.0),  # 3: behind
            (50.0, 61.0),  # 4: 90 degrees left, outside the half-angle
            (62.0, 50.0),  # 5: exactly at the look-ahead: not nearer than it
            (53.0, 45.0),  # 6: 59 degrees right, 5.83 away
        ]
    )
    found = cone_obstacles(RULE, 0, 0.0, robots, buckets, carried_bucket=-1, count=5)
    assert [kind for kind, _, _ in found] == [_kernel.ROBOT] * 3
    distances = [d for _, d, _ in found]
    bearings = [b for _, _, b in found]
    assert distances == pytest.approx([math.hypot(3, 5), math.hypot(5, 5), 8.0])
    assert bearings == pytest.approx([-math.atan2(5, 3), math.pi / 4, 0.0])
    assert cone_obstacles(RULE, 0, 0.0, robots, buckets, carried_bucket=-1, count=2) == found[:2]


def test_cone_turns_with_the_heading_and_counts_buckets_only_while_carrying():
    robots, buckets = scene([(50.0, 50.0), (50.0, 40.0)], [(50.0, 50.0), (50.0, 58.0), (47.0, 45.0)])
    north = math.pi / 2
    # Heading north: the robot south of it is behind; buckets are ignored while carrying nothing.
    assert cone_obstacles(RULE, 0, north, robots, buckets, carried_bucket=-1, count=3) == []
    # Carrying bucket 0 (its own, skipped), bucket 1 straight ahead counts; bucket 2 is behind.
    found = cone_obstacles(RULE, 0, north, robots, buckets, carried_bucket=0, count=3)
    assert found == [(_kernel.BUCKET, pytest.approx(8.0), pytest.approx(0.0))]
    # Heading south: the robot 10 away straight ahead, then bucket 2 (5.83 away) is nearer still.
    south = -math.pi / 2
    found = cone_obstacles(RULE, 0, south, robots, buckets, carried_bucket=0, count=3)
    assert [(k, round(d, 6)) for k, d, _ in found] == [
        (_kernel.BUCKET, round(math.hypot(3, 5), 6)),
        (_kernel.ROBOT, 10.0),
    ]
    gothru = ConeRule(HALF_ANGLE, 12.0, robots=False, buckets=True, walls=False, width=100.0, height=150.0)
    assert [k for k, _, _ in cone_obstacles(gothru, 0, south, robots, buckets, 0, 3)] == [_kernel.BUCKET]


def test_walls_count_at_the_perpendicular_distance_when_configured():
    robots, buckets = scene([(95.0, 145.0)])
    walls = ConeRule(HALF_ANGLE, 12.0, robots=True, buckets=True, walls=True, width=100.0, height=150.0)
    # Heading north-east, 5 from the east wall and 5 from the north wall, both normals 45 degrees off.
    found = cone_obstacles(walls, 0, math.pi / 4, robots, buckets, -1, 3)
    assert found == [
        (_kernel.WALL, 5.0, pytest.approx(-math.pi / 4)),
        (_kernel.WALL, 5.0, pytest.approx(math.pi / 4)),
    ]
    assert cone_obstacles(RULE, 0, math.pi / 4, robots, buckets, -1, 3) == []


def test_every_field_matches_the_kernels_state_at_each_decision():
    warehouse = raw_env(["robots=20", "actions=paper_base", "duration=40", "window=20", "state=[position]"])
    warehouse.reset(seed=2)
    names = warehouse.observation_names
    field = {name: k for k, name in enumerate(names)}
    sim = warehouse._sim
    fleet = sim.fleet
    lookahead = fleet.params.cone_lookahead
    last_decision = {}
    conflicts = blocked = 0
    for agent in warehouse.agent_iter():
        observation, _, terminated, truncated, info = warehouse.last()
        if terminated or truncated:
            warehouse.step(None)
            continue
        robot = int(agent.split("_")[1])
        now = info["time_s"]
        assert fleet.time == pytest.approx(now)
        assert observation in warehouse.observation_space(agent)
        heading = float(fleet.headings[robot])
        assert observation[field["heading_cos"]] == pytest.approx(math.cos(heading), abs=1e-6)
        assert observation[field["heading_sin"]] == pytest.approx(math.sin(heading), abs=1e-6)
        speed = float(np.hypot(*fleet.velocities[robot]))
        assert observation[field["speed"]] == pytest.approx(speed / 50.0, abs=1e-6)
        assert observation[field["carrying"]] == (fleet.carrying[robot] >= 0)
        task = sim.executor.tasks[robot]
        kind = "roam" if task is None else task.kind.value
        assert [observation[field[f"task_{k}"]] for k in ("deliver", "replenish", "store", "roam")] == [
            float(k == kind) for k in ("deliver", "replenish", "store", "roam")
        ]
        goal = fleet.goals[robot] - fleet.positions[robot]
        assert observation[field["goal_distance"]] == pytest.approx(
            np.hypot(*goal) / math.hypot(200, 300), abs=1e-6
        )
        assert observation[field["since_decision_s"]] == pytest.approx(
            now - last_decision.get(robot, 0.0), abs=1e-4
        )
        # The nearest obstacle in the cone is what the kernel's own cone test finds now.
        kernel_kind, _, kernel_distance = fleet.cone_obstacle(robot)
        if observation[field["blocked"]] == 1.0:
            blocked += 1
        else:
            conflicts += 1
            assert kernel_kind != _kernel.NONE
        if kernel_kind == _kernel.NONE:
            assert observation[field["obstacle0_distance"]] == 1.0
            assert observation[field["obstacle0_robot"]] == observation[field["obstacle0_bucket"]] == 0.0
        else:
            assert observation[field["obstacle0_distance"]] == pytest.approx(
                kernel_distance / lookahead, abs=1e-6
            )
            kinds = {_kernel.ROBOT: "robot", _kernel.BUCKET: "bucket", _kernel.WALL: "wall"}
            assert observation[field[f"obstacle0_{kinds[kernel_kind]}"]] == 1.0
            assert abs(observation[field["obstacle0_bearing"]]) <= 1.0
            assert observation[field["obstacle0_distance"]] <= observation[field["obstacle1_distance"]]
        # The position feature's one-hot: cell row * 10 + column of a 10 x 4 grid over the 200 x 300 map.
        x, y = fleet.positions[robot]
        cell = min(int(y / 300 * 4), 3) * 10 + min(int(x / 200 * 10), 9)
        one_hot = observation[field["position[0]"] : field["position[39]"] + 1]
        assert one_hot.sum() == 1.0 and one_hot[cell] == 1.0
        assert warehouse.state_index(agent) == cell
        last_decision[robot] = now
        warehouse.step(int(robot % 5))
    assert conflicts > 100 and blocked > 0  # both triggers were seen
