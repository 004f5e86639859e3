"""The reference's single-precision motion (motion.float_velocity_quirk) against float32 arithmetic done here.

The expectations are computed with numpy's float32 from the reference's update rule as the reference sheet
states it, or are the Java reference's own measurements (benchmarks/reference/java_lone_robot_legs.csv).
"""

import math

import numpy as np
import pytest

from ei_framework import _kernel as k
from ei_framework.sim.motion import MotionConfig, fleet_params
from ei_framework.world.config import WorldConfig

F = np.float32
START = (25.0, 150.0)


def lone_fleet(quirk: bool) -> k.Fleet:
    world = WorldConfig()
    params = fleet_params(world, MotionConfig(float_velocity_quirk=quirk), dt=None, seed=0)
    robots = k.Discs(np.array([START]), np.array([world.robot_radius]))
    return k.Fleet(params, robots, k.Discs(np.zeros((0, 2)), np.zeros(0)))


def step_once(fleet: k.Fleet):
    """One reference step (a checkpoint returns after it without shaping it)."""
    return fleet.advance(60.0, checkpoint=fleet.time + 1e-6)


def leg(quirk: bool, distance: float) -> tuple[float, int, list[tuple[float, float, float]]]:
    """A lone robot from rest at START to a goal `distance` east: (seconds, steps, per-step (t, x, vx))."""
    fleet = lone_fleet(quirk)
    fleet.set_reflex(-1, k.CONFLICT, k.Reflex(k.REFLEX_EVADE, 0.25))
    fleet.set_reflex(-1, k.BLOCKED, k.Reflex(k.REFLEX_EVADE, 0.0))
    fleet.move_to(0, *START)  # a zero-length move: the leg's move then acts at once, as a task's next step
    started = fleet.advance(60.0)
    assert started is not None and started[2] == k.ARRIVED
    t0, s0 = started[0], fleet.steps_taken
    fleet.move_to(0, START[0] + distance, START[1])
    trace = []
    while True:
        event = step_once(fleet)
        trace.append((fleet.time - t0, float(fleet.positions[0, 0]), float(fleet.velocities[0, 0])))
        if event is not None and event[2] == k.ARRIVED:
            return event[0] - t0, fleet.steps_taken - s0, trace
        assert fleet.time < 30.0, "the robot never arrived"


def reference_velocity_step(old: float, wanted: float, dt: float, max_accel: float = 100.0) -> float:
    """The reference's velocity change along one axis (sheet section 4), with its float32 roundings."""
    rate = float(F(float(F(wanted) - F(old)) / dt))
    if rate * rate > float(F(max_accel) * F(max_accel)):
        return float(F(float(F(old)) + float(F(max_accel)) * dt * (rate / abs(rate))))
    return float(F(wanted))


def test_braking_can_end_a_hair_short_of_rest_as_in_the_reference():
    # The 30-unit leg brakes from full speed; its last braking step ends on the braking's own event.
    _, _, trace = leg(True, 30.0)
    end = next(i for i in range(1, len(trace)) if trace[i][2] < 1e-3 and trace[i - 1][2] > 1.0)
    (t_before, _, v_before), (t_end, _, v_end) = trace[end - 1], trace[end]
    expected = reference_velocity_step(v_before, 0.0, t_end - t_before)
    assert expected != 0.0  # the rounded rate exceeds the limit: the residue of the reference
    assert v_end == expected
    assert v_end == pytest.approx(1.1920929e-06, rel=1e-6)  # Java's velocity at that step (1.144 s)


def test_without_the_quirk_braking_ends_at_rest_exactly():
    _, _, trace = leg(False, 30.0)
    end = next(i for i in range(1, len(trace)) if trace[i][2] < 1e-3 and trace[i - 1][2] > 1.0)
    assert trace[end][2] == 0.0


@pytest.mark.parametrize(
    ("distance", "seconds", "steps"),
    [(9.0, 0.6093, 6), (30.0, 1.9383, 16), (100.0, 2.7864, 22), (150.0, 3.7705, 29)],
)
def test_lone_legs_take_the_java_references_time_and_steps(distance, seconds, steps):
    taken, counted, _ = leg(True, distance)
    assert counted == steps
    assert taken == pytest.approx(seconds, abs=1e-4)


def test_without_the_quirk_the_30_unit_leg_comes_back_at_once():
    # At rest exactly after the overshoot, it turns, drives back and brakes to rest in one step.
    taken, counted, _ = leg(False, 30.0)
    assert counted == 12
    assert taken == pytest.approx(1.576, abs=1e-9)


def test_positions_and_velocities_hold_single_precision_values():
    _, _, trace = leg(True, 100.0)
    for _, x, vx in trace:
        assert float(F(x)) == x
        assert float(F(vx)) == vx


def overspeeds(heading: float, speed: float = 50.0) -> bool:
    """Whether the float32 target components at `speed` along `heading` exceed the limit in float32."""
    h = F(heading)
    x, y = F(float(F(speed)) * math.cos(float(h))), F(float(F(speed)) * math.sin(float(h)))
    return bool(x * x + y * y > F(speed) * F(speed))


def cruise_steps(heading: float) -> list[float]:
    """Step lengths of a robot driving at full speed along `heading`, from 1 s to 2 s (long after 0.5 s)."""
    fleet = lone_fleet(True)
    fleet.set_heading(0, heading)
    fleet.drive(0, heading, 50.0, 10.0)
    assert fleet.advance(1.0) is None
    lengths = []
    while fleet.time < 2.0:
        before = fleet.time
        step_once(fleet)
        lengths.append(fleet.time - before)
    return lengths


def test_full_speed_along_an_overspeeding_heading_holds_every_step_at_its_minimum():
    headings = np.linspace(0.1, 1.5, 400)
    over = next(float(h) for h in headings if overspeeds(float(h)))
    under = next(float(h) for h in headings if not overspeeds(float(h)))
    min_step = float(F(2.5) / F(3.0) / F(50.0))
    max_step = float(F(1.8) * F(4.0) / F(50.0))
    assert cruise_steps(over) == pytest.approx([min_step] * len(cruise_steps(over)))
    assert max(cruise_steps(under)) == pytest.approx(max_step)
