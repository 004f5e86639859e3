"""Two carrying robots that nearly touch in a storage cross-aisle can lock for good, as in the reference.

The scene is taken from a seeded run of the original world at 10 robots (seed 5, t = 330 s): robot 0 at
(142.73, 152.43) bound for (195, 271.5), robot 1 at (134.72, 152.23) bound for (195, 159), both carrying,
both in the reference evade, their discs 0.007 apart between four stored buckets. Each robot's best gap lies
about 65 degrees off the bearing to the other, inside the conflict cone, so every move it makes (the first
one after its 0.5-s penalty included) is rejected by the other's disc, and the pair never parts.

The independent expectation is the Java reference put into the same state outside this repository (both
robots, their buckets and goals, and these stored buckets; every other robot parked far away): neither
robot moves in 30 s, and each collides with the other 48 times, every 0.5-s penalty plus a step. Such locks
make the heavy tail of the robot-collision count at 10 robots (docs/world.md, "Mismatches and open points").
"""

from __future__ import annotations

import numpy as np

from ei_framework import _kernel
from ei_framework.sim.motion import MotionConfig, fleet_params
from ei_framework.world.config import WorldConfig

ROBOTS = np.array([[142.7290802001953, 152.42599487304688], [134.724609375, 152.22833251953125]])
HEADINGS = (-2.0594131760193712, -1.1126075235768338)  # radians, as the evade last pointed them
GOALS = ((195.0, 271.5), (195.0, 159.0))  # the +y approach points of two word stations
STORED = np.array(
    [[125.2, y] for y in (140.42857142857144, 159.57142857142856, 178.71428571428572)]
    + [[150.4, y] for y in (140.42857142857144, 159.57142857142856, 178.71428571428572)]
)
JAVA_COLLISIONS_IN_30_S = 48  # per robot, all against the other robot


def locked_pair(seed: int) -> _kernel.Fleet:
    """The two robots of the scene, each carrying the bucket under it, in evade towards its goal."""
    world = WorldConfig()
    params = fleet_params(world, MotionConfig(), dt=None, seed=seed)
    buckets = np.vstack([ROBOTS, STORED])
    fleet = _kernel.Fleet(
        params,
        _kernel.Discs(ROBOTS, np.full(2, world.robot_radius)),
        _kernel.Discs(buckets, np.full(len(buckets), world.bucket_radius)),
    )
    for robot in (0, 1):
        assert fleet.pickup(robot, robot, world.tolerance)
        fleet.set_heading(robot, HEADINGS[robot])
        fleet.move_to(robot, *GOALS[robot])
    fleet.set_reflex(-1, _kernel.CONFLICT, _kernel.Reflex(_kernel.REFLEX_EVADE, 0.25))
    fleet.set_reflex(-1, _kernel.BLOCKED, _kernel.Reflex(_kernel.REFLEX_EVADE, 0.0))
    for robot in (0, 1):
        fleet.begin_evade(robot, 0.0)
    return fleet


def test_a_nearly_touching_carrying_pair_stays_locked_as_in_the_reference():
    for seed in (1, 2, 3):
        fleet = locked_pair(seed)
        fleet.advance(30.0)
        assert np.array_equal(fleet.positions, ROBOTS), "a locked robot moved"
        collisions = np.asarray(fleet.collisions)
        assert np.all(collisions[:, 1:] == 0), "only the other robot's disc rejects the moves"
        # One rejected move per penalty and a step or two, as Java's 48: within 15 %.
        for count in collisions[:, 0]:
            assert abs(int(count) - JAVA_COLLISIONS_IN_30_S) <= 0.15 * JAVA_COLLISIONS_IN_30_S
