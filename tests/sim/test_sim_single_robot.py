"""One robot, one bucket, one word station: the first letter's time from the kinematics by hand.

World: a dictionary of the single word "a" and a single colour, so the bucket's whole stock (10 bundles of
'a') is requested. One bucket means a 1 x 1 storage grid: the bucket sits at the centre of the usable
area, (100, 150); the word station is at (195, 150). As in the reference, no word exists when the robot
asks for its first task, so that task is a roam to a random goal; the delivery comes next. The trip is

    start -> roam goal (d0), roam goal -> bucket (d1), pickup 0.5 s, bucket -> approach (195, 159) (d2),
    approach -> centre (9 units), transfer 2 s; the letter counts as placed when the transfer starts.

Each drive from rest is bang-bang with a = 100, v = 50: t(d) = d / v + v / a if d >= v^2 / a = 25, else
2 sqrt(d / a). The cruise-estimate quirk is switched off here, and the fixed step dt = 1/60 s is used, so
that the bounds below are the stepper's alone. Per leg the discrete stepper deviates from t(d) by:
  +1 step   the aiming rule turns a robot at rest that wants no speed yet without moving it;
  +1 step   arrival is seen by the evaluation after the one that brought the speed to 0;
  +-1 step  braking starts at the first step where v^2 / 2a exceeds the distance (quantised onset);
  -1/2 step velocity-first Euler is a*dt^2/2 per step ahead of the exact motion (0.42 units at 50);
  + creep   discrete braking stops up to v*dt short of where v^2/2a says; by then every braking step has
            set frustration f = (f + 1) / 2, so f ~ 1 and the robot finishes at vmax/128 = 0.39 units/s,
            and it is not at rest, so it creeps on until the aiming rule stops it tolerance/6 past the
            goal: at most (tolerance/3 + tolerance/6) / (vmax/128) = 3.2 s.
Hence each leg lies in [t(d) - 2 dt, t(d) + 3 dt + 3.2 s]. The station parts are exact: the pickup holds
0.5 s, and the letter counts when the robot arrives at the free station's centre (seen within a step).
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

import ei_framework.world.warehouse as warehouse_module
from ei_framework import _kernel
from ei_framework.api import Roam
from ei_framework.sim.motion import MotionConfig, fleet_params
from ei_framework.sim.simulation import Simulation
from ei_framework.world.config import WorldConfig
from ei_framework.world.dictionary import parse_words
from tests.sim.simkit import make_spec

DT = 1.0 / 60.0
V, A = 50.0, 100.0
TOLERANCE = 2.5
CREEP_MAX_S = (TOLERANCE / 3 + TOLERANCE / 6) / (V / 128)


def bang_bang_time(d: float) -> float:
    return d / V + V / A if d >= V * V / A else 2.0 * math.sqrt(d / A)


@pytest.fixture
def one_letter_world(monkeypatch):
    monkeypatch.setattr(warehouse_module, "load_dictionary", lambda: parse_words(b"a\n"))
    return WorldConfig(n_buckets=1, n_word_stations=1, n_letter_stations=1, colour_probabilities=(1.0,))


def run_recording_letters(world: WorldConfig, seed: int, duration: float):
    """Run the scene: the simulation, the robot's start, the time of each letter placed, and the summary."""
    spec = make_spec(
        world=world,
        motion=MotionConfig(cruise_estimate_quirk=False),
        robots=1,
        duration_s=duration,
        window_s=duration / 2,
        seed=seed,
        dt_s=DT,
    )
    sim = Simulation(spec)
    start = np.array(sim.fleet.positions[0])
    letters: list[float] = []
    sim.step_times = {}  # type: ignore[attr-defined]
    previous = ["Move"]

    def observer(s: Simulation) -> None:
        if s.warehouse.letters_placed > len(letters):
            letters.append(s.fleet.time)
        current = type(s.executor.current[0]).__name__.removesuffix("Step")
        if current != previous[0]:
            s.step_times.setdefault(f"{previous[0]}->{current}", s.fleet.time)  # type: ignore[attr-defined]
            previous[0] = current

    summary = sim.run(observer=observer)
    return sim, start, letters, summary


def test_the_scene_is_the_one_computed_by_hand(one_letter_world):
    sim = Simulation(make_spec(world=one_letter_world, robots=1, duration_s=1.0, window_s=0.5))
    np.testing.assert_allclose(sim.fleet.bucket_positions[0], (100.0, 150.0))
    np.testing.assert_allclose(sim.warehouse.word_stations[0].xy, (195.0, 150.0))
    assert sim.warehouse.inventory.total_letters() == 40  # floor(0.8 * 52 / 4 + 0.5) = 10 bundles


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_first_letter_time_from_kinematics(one_letter_world, seed):
    probe = Simulation(
        make_spec(
            world=one_letter_world,
            motion=MotionConfig(cruise_estimate_quirk=False),
            robots=1,
            duration_s=1.0,
            window_s=0.5,
            seed=seed,
            dt_s=DT,
        )
    )
    start = np.array(probe.fleet.positions[0])
    # The run's first task is this same draw: the allocator's random stream is seeded by the run's seed.
    probe.executor.start(0.0)
    roam = probe.executor.tasks[0]
    assert isinstance(roam, Roam)
    goal = np.array([roam.x, roam.y])
    d0 = float(np.hypot(*(goal - start)))
    d1 = float(np.hypot(*(np.array([100.0, 150.0]) - goal)))
    legs = [d0, d1, float(np.hypot(195.0 - 100.0, 159.0 - 150.0)), 9.0]
    fastest = sum(bang_bang_time(d) for d in legs) + 0.5
    latest = fastest + len(legs) * (3 * DT + CREEP_MAX_S)
    sim, _, letters, summary = run_recording_letters(one_letter_world, seed, latest + 1.0)
    assert letters, "no letter was placed"
    first = letters[0]
    assert fastest - 2 * len(legs) * DT <= first <= latest
    # Every word is one letter, so each letter completes a word when its 2-s transfer ends, and the station
    # then blocks 5 s more: letters are at least 7 s apart, and a word completes 2 s after its letter.
    assert summary["letters_placed"] == len(letters)
    assert summary["words_completed"] == sum(t + 2.0 <= summary["sim_seconds"] + 1e-9 for t in letters)
    assert all(b - a >= 7.0 - 1e-9 for a, b in itertools.pairwise(letters))
    assert sum(summary["collisions"].values()) == 0
    assert sim.executor.pickups_aborted == 0
    times = sim.step_times  # type: ignore[attr-defined]
    assert times["Move->Pickup"] + 0.5 == pytest.approx(times["Pickup->Move"], abs=1e-9)
    # The transfer starts when the robot files its request at the free station; Python sees the count at
    # the loop's next stop, at most one step later, and 2 s before the transfer ends.
    assert 0.0 <= first - times["Move->WordTransfer"] <= DT + 1e-9


def test_a_braked_leg_arrives_at_rest_on_time():
    """The root cause in isolation: 100 units facing the goal take exactly t(100) = 2.5 s plus one step."""
    motion = MotionConfig(cruise_estimate_quirk=False)
    params = fleet_params(WorldConfig(no_interaction=True), motion, dt=DT, seed=1)
    robot = _kernel.Discs(np.array([[50.0, 150.0]]), np.array([4.0]))
    fleet = _kernel.Fleet(params, robot, _kernel.Discs(np.zeros((0, 2)), np.zeros(0)))
    fleet.move_to(0, 150.0, 150.0)
    event = fleet.advance(10.0)
    assert event is not None and event[2] == _kernel.ARRIVED
    assert bang_bang_time(100.0) - 2 * DT <= event[0] <= bang_bang_time(100.0) + 3 * DT
    assert abs(fleet.positions[0, 0] - 150.0) < 0.5
