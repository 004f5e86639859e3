"""Shared builders for the method tests: hand-placed kernel scenes, methods built as the CLI builds them."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ei_framework import _kernel as k
from ei_framework.api import METHODS, Conflict, CoordinationMethod, build_params

BUILTIN = [
    "original", "best_evade", "repel", "noise", "aggression", "dynamic_window",
    "north", "east", "south", "west", "left", "right", "forward", "back",
]  # fmt: skip
"""The methods of ei_plugins; outside packages may register more, which these tests leave alone."""

R = 4.0
DT = 1 / 60
CENTRE = (100.0, 150.0)  # of the default 200 x 300 map: walls are far from every manoeuvre below


def fleet_of(robots, buckets=(), heading: float = 0.0, **overrides: Any) -> k.Fleet:
    """A fleet of radius-4 robots and buckets at the given centres; robot 0 faces ``heading``."""
    params = k.FleetParams()
    for name, value in overrides.items():
        setattr(params, name, value)
    rc = np.asarray(robots, dtype=float).reshape(-1, 2)
    bc = np.asarray(buckets, dtype=float).reshape(-1, 2)
    fleet = k.Fleet(params, k.Discs(rc, np.full(len(rc), R)), k.Discs(bc, np.full(len(bc), R)))
    fleet.set_heading(0, heading)
    return fleet


def make_method(name: str, fleet: k.Fleet, rng: Any = None, **params: Any) -> CoordinationMethod:
    """The registered method ``name`` with validated params, serving ``fleet``."""
    cls = METHODS.get(name)
    return cls(build_params(cls, "method", params), fleet, rng or np.random.default_rng(0))


def conflict(
    robot: int = 0, trigger: int = k.CONFLICT, other_kind: int = k.NONE, other: int = -1
) -> Conflict:
    """A decision point at time 0 (the scenes below decide before the first step)."""
    return Conflict(0.0, robot, trigger, other_kind, other)


def angle_between(a: float, b: float) -> float:
    """Smallest absolute difference of two angles, radians."""
    return abs(math.remainder(a - b, 2 * math.pi))


def done_times(log: np.ndarray, robot: int = 0) -> list[float]:
    """Times of robot's MANOEUVRE_DONE events in a drained log."""
    return [float(t) for t in log["time"][(log["kind"] == k.MANOEUVRE_DONE) & (log["robot"] == robot)]]
