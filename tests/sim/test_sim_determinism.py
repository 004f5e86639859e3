"""A RunSpec fixes a run: the same spec twice gives the same summary, another seed another one."""

from __future__ import annotations

from ei_framework.sim.simulation import Simulation
from tests.sim.simkit import comparable, make_spec


def test_same_spec_same_summary():
    spec = make_spec(robots=20, duration_s=40.0, window_s=20.0, seed=7)
    assert comparable(Simulation(spec).run()) == comparable(Simulation(spec).run())


def test_different_seeds_differ():
    a = comparable(Simulation(make_spec(robots=20, duration_s=40.0, window_s=20.0, seed=7)).run())
    b = comparable(Simulation(make_spec(robots=20, duration_s=40.0, window_s=20.0, seed=8)).run())
    a.pop("seed"), b.pop("seed")
    assert a["distance"] != b["distance"]
    assert a != b
