"""The dynamic-window binding: bound argument types, a hand-computed answer, a bounded, interruptible call."""

import math
import signal
import time

import numpy as np
import pytest

from ei_framework import _kernel as k
from ei_framework.api import METHODS, ConfigError, build_params

MAP = k.MapRect(200.0, 300.0)
NO_OBSTACLES = k.MovingDiscs(np.zeros((0, 2)), np.zeros((0, 2)), np.zeros(0))


def test_an_open_floor_drives_at_the_goal_at_top_speed():
    robot = k.DynamicWindowRobot((100.0, 150.0), (0.0, 0.0), 4.0, (190.0, 150.0))
    params = k.DynamicWindowParams(max_speed=10.0, max_accel=1000.0, window=1.0, headings=4, speeds=1)
    best = k.evaluate_dynamic_window(robot, NO_OBSTACLES, MAP, params)
    # Heading 0 at 10: goal term 1; the nearest wall stays 90 - 4 away (capped at 24: term 1); speed term 0.5.
    assert (best.found, best.heading, best.speed) == (True, 0.0, 10.0)
    assert best.score == pytest.approx(2.5)
    assert best.candidates_kept == 5  # rest, and one speed on each of 4 headings


def test_parameters_have_the_kernels_defaults_and_are_checked_when_made():
    p = k.DynamicWindowParams()
    assert (p.max_speed, p.max_accel, p.window, p.horizon, p.headings, p.speeds) == (
        50.0,
        100.0,
        0.25,
        1.0,
        32,
        5,
    )
    assert (p.weight_goal, p.weight_clearance, p.weight_speed, p.clearance_cap) == (1.0, 1.0, 0.5, 24.0)
    with pytest.raises(TypeError):
        k.DynamicWindowParams(50.0)  # keywords only: ten numbers in a row are unreadable
    with pytest.raises(ValueError, match="weight_goal"):
        k.DynamicWindowParams(weight_goal=math.nan)


def test_headings_times_speeds_is_bounded_with_a_clear_error():
    limit = k.DYNAMIC_WINDOW_MAX_CANDIDATES
    assert limit == 2**20
    k.DynamicWindowParams(headings=1024, speeds=1024)  # exactly the limit
    with pytest.raises(ValueError, match=r"at most 1048576 candidates, got 1025 x 1024"):
        k.DynamicWindowParams(headings=1025, speeds=1024)
    # Made once and checked then: it cannot be changed into an unbounded grid afterwards.
    p = k.DynamicWindowParams()
    with pytest.raises(AttributeError):
        p.headings = 100_000  # type: ignore[misc]


def test_the_method_refuses_too_many_candidates_by_config_key():
    cls = METHODS.get("dynamic_window")
    with pytest.raises(ConfigError, match=r"method\.headings=4096 with speeds=1024 is invalid"):
        build_params(cls, "method", {"headings": 4096, "speeds": 1024})


class Interrupted(Exception):
    pass


def test_a_long_evaluation_honours_a_signal_while_it_runs():
    # A million reachable candidates against 1000 far obstacles: a billion collision tests, many seconds.
    rng = np.random.default_rng(0)
    far = k.MapRect(1e6, 1e6)
    centres = np.column_stack([rng.uniform(9e5, 9.9e5, 1000), rng.uniform(9e5, 9.9e5, 1000)])
    obstacles = k.MovingDiscs(centres, np.zeros((1000, 2)), np.full(1000, 4.0))
    robot = k.DynamicWindowRobot((1000.0, 1000.0), (0.0, 0.0), 4.0, (2000.0, 1000.0))
    params = k.DynamicWindowParams(max_accel=1e6, headings=1024, speeds=1024)
    # The whole call would take about 100 times one with a hundredth of the candidates (timed here, on this
    # machine and build, sanitizers included).
    start = time.monotonic()
    k.evaluate_dynamic_window(
        robot, obstacles, far, k.DynamicWindowParams(max_accel=1e6, headings=1024, speeds=10)
    )
    one_percent = time.monotonic() - start

    def interrupt(signum, frame):
        raise Interrupted

    previous = signal.signal(signal.SIGALRM, interrupt)
    try:
        signal.setitimer(signal.ITIMER_REAL, 0.2)
        start = time.monotonic()
        with pytest.raises(Interrupted):
            k.evaluate_dynamic_window(robot, obstacles, far, params)
        elapsed = time.monotonic() - start
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0.0)
        signal.signal(signal.SIGALRM, previous)
    # Without the check the handler would run only once the whole evaluation had returned.
    assert elapsed < 0.5 + 20 * one_percent
