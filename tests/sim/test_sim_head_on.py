"""Two robots driving at each other head-on must both stop for a CONFLICT naming the other robot.

Robot 0 starts at (50, 150) facing +x (the initial heading), robot 1 at (150, 150); each is sent to the
other's start. With no reflex installed the kernel stops advance() at every conflict and we answer with the
reference evade, as the original method does. The forward cone (+-73.6 deg) holds the other robot dead
ahead, so each robot's first conflict is with the other, once the centre distance falls below the
look-ahead of 3 radii = 12, and before the discs (radius 4, touching at 8) can touch.
"""

from __future__ import annotations

import numpy as np

from ei_framework import _kernel
from ei_framework.sim.motion import MotionConfig, fleet_params
from ei_framework.world.config import WorldConfig


def test_head_on_robots_both_raise_a_robot_conflict_naming_each_other():
    params = fleet_params(WorldConfig(), MotionConfig(), dt=1.0 / 60.0, seed=5)
    starts = np.array([[50.0, 150.0], [150.0, 150.0]])
    no_buckets = _kernel.Discs(np.zeros((0, 2)), np.zeros(0))
    fleet = _kernel.Fleet(params, _kernel.Discs(starts, np.array([4.0, 4.0])), no_buckets)
    fleet.move_to(0, 150.0, 150.0)
    fleet.move_to(1, 50.0, 150.0)
    first_conflict: dict[int, tuple] = {}
    gap_at_conflict: dict[int, float] = {}
    while len(first_conflict) < 2:
        event = fleet.advance(10.0)
        assert event is not None, "the robots never conflicted"
        _, robot, kind, other_kind, other = event
        assert kind == _kernel.CONFLICT, f"unexpected event {event} before both conflicts"
        if robot not in first_conflict:
            first_conflict[robot] = (other_kind, other)
            gap_at_conflict[robot] = float(np.hypot(*(fleet.positions[0] - fleet.positions[1])))
        fleet.begin_evade(robot, 0.25)
    assert first_conflict[0] == (_kernel.ROBOT, 1)
    assert first_conflict[1] == (_kernel.ROBOT, 0)
    for robot in (0, 1):
        assert 8.0 < gap_at_conflict[robot] < 12.0
    log = fleet.drain_log()
    assert not np.any(log["kind"] == _kernel.COLLIDED), "the robots touched before both saw the conflict"
