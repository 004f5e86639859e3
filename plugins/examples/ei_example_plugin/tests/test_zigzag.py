"""Unit tests of the zigzag method against a recording stand-in for the kernel fleet."""

from __future__ import annotations

import math

import numpy as np
import pytest
from ei_framework import _kernel
from ei_framework.api import METHODS, ConfigError, Conflict, Reflex, build_params, wrap_angle

from ei_example_plugin.zigzag import Zigzag


class RecordingFleet:
    """The part of ``_kernel.Fleet`` a method touches: headings, params, robot_count, begin_drive."""

    def __init__(self, headings: list[float]) -> None:
        self.headings = np.array(headings, dtype=float)
        self.params = _kernel.FleetParams()
        self.robot_count = len(headings)
        self.drives: list[tuple[int, float, float, float]] = []

    def begin_drive(self, robot: int, heading: float, speed: float, duration: float) -> None:
        self.drives.append((robot, heading, speed, duration))


def make(fleet: RecordingFleet, **values: object) -> Zigzag:
    params = build_params(Zigzag, "method", dict(values))
    return Zigzag(params, fleet, np.random.default_rng(0))


def conflict(robot: int, trigger: int = _kernel.CONFLICT) -> Conflict:
    return Conflict(time_s=1.0, robot=robot, trigger=trigger, other_kind=_kernel.NONE, other=-1)


def test_registered_through_the_entry_point():
    assert METHODS.get("zigzag") is Zigzag


def test_sides_alternate_per_robot_counter_clockwise_first():
    fleet = RecordingFleet([0.0, math.pi / 2])
    method = make(fleet)
    for robot in (0, 0, 1, 0):
        method.respond(conflict(robot))
    headings = [(robot, round(heading, 12)) for robot, heading, _, _ in fleet.drives]
    # Reverse of 0 is pi: +60 deg wraps to -120 deg, -60 deg gives +120 deg. Robot 1 (heading 90 deg)
    # starts its own sequence: reverse -90 deg, +60 deg gives -30 deg.
    assert headings == [
        (0, round(-2 * math.pi / 3, 12)),
        (0, round(2 * math.pi / 3, 12)),
        (1, round(-math.pi / 6, 12)),
        (0, round(-2 * math.pi / 3, 12)),
    ]
    assert all(speed == fleet.params.max_speed and duration == 0.2 for _, _, speed, duration in fleet.drives)


def test_a_blocked_robot_zigzags_too():
    fleet = RecordingFleet([0.0])
    make(fleet).respond(conflict(0, _kernel.BLOCKED))
    assert len(fleet.drives) == 1


def test_only_the_one_sided_variant_has_a_reflex():
    fleet = RecordingFleet([0.0])
    alternating = make(fleet)
    assert alternating.reflex(_kernel.CONFLICT) is None
    assert alternating.reflex(_kernel.BLOCKED) is None
    one_sided = make(fleet, alternate=False, angle_deg=45, duration_ms=300)
    expected = Reflex(
        _kernel.REFLEX_DRIVE_RELATIVE,
        duration_s=0.3,
        speed=fleet.params.max_speed,
        angle_rad=math.pi + math.radians(45),
    )
    assert one_sided.reflex(_kernel.CONFLICT) == expected
    assert one_sided.reflex(_kernel.BLOCKED) == expected


@pytest.mark.parametrize("heading", [-math.pi, -1.0, 0.0, 0.5, 2.0, math.pi])
def test_respond_drives_the_heading_the_reflex_would(heading):
    fleet = RecordingFleet([heading])
    method = make(fleet, alternate=False)
    method.respond(conflict(0))
    reflex = method.reflex(_kernel.CONFLICT)
    assert reflex is not None
    # The kernel's relative-drive reflex: wrap(heading + angle), to (-pi, pi].
    assert fleet.drives[0][1] == wrap_angle(heading + reflex.angle_rad)
    assert -math.pi < fleet.drives[0][1] <= math.pi


def test_labels_tell_the_variants_apart():
    fleet = RecordingFleet([0.0])
    assert make(fleet).describe() == "zigzag(60deg,200ms)"
    assert make(fleet, alternate=False, duration_ms=12.5).describe() == "zigzag(60deg,12.5ms,one-sided)"


@pytest.mark.parametrize(
    ("values", "message"),
    [
        ({"duration_ms": 0}, "method.duration_ms=0.0 is invalid"),
        ({"angle_deg": 200}, "method.angle_deg=200.0 is invalid"),
        ({"alternate": "yes"}, "method.alternate: expected true or false"),
        ({"side": 1}, "method.side: unknown parameter"),
    ],
)
def test_bad_parameters_are_refused_with_the_key(values, message):
    with pytest.raises(ConfigError, match=message):
        build_params(Zigzag, "method", values)
