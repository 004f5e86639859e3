"""The loop must reach every wake-up time even when float steps land an ulp short of it.

The kernel's clock is steps * dt; the run's end, station wake-ups and the window start are sums of
seconds. 23 * (1/60) < 23/60 by one ulp, and the kernel's advance() counts a time within 1e-9 s as
reached: a loop that then compares strictly would ask again forever.
"""

from __future__ import annotations

import signal

import pytest

from ei_framework.sim.simulation import Simulation
from tests.sim.simkit import make_spec


@pytest.fixture
def deadline():
    def expired(signum, frame):
        raise TimeoutError("Simulation.run did not return: the loop is stuck at a wake-up time")

    previous = signal.signal(signal.SIGALRM, expired)
    signal.alarm(20)
    yield
    signal.alarm(0)
    signal.signal(signal.SIGALRM, previous)


def test_run_ends_when_the_step_count_lands_an_ulp_before_the_end(deadline):
    assert 23 * (1.0 / 60.0) < 23.0 / 60.0  # the premise of the test
    summary = Simulation(make_spec(robots=5, duration_s=23.0 / 60.0, window_s=0.1)).run()
    assert summary["sim_seconds"] == pytest.approx(23.0 / 60.0, abs=1e-9)


def test_busy_run_reaches_every_station_wake_up(deadline):
    # Station transfers end at request time + 2 s or + 3 s; over many transfers some end an ulp off a step.
    summary = Simulation(make_spec(robots=40, duration_s=60.0, window_s=30.0, seed=0)).run()
    assert summary["sim_seconds"] == pytest.approx(60.0, abs=1e-9)
