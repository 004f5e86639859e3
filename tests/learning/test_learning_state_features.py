"""State features (paper section 4.3) on hand-placed robots, and their mixed-radix combination."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest

from ei_framework import _kernel
from ei_framework.api import STATE_FEATURES, TaskKind, build_params
from ei_framework.sim.coordinator import Coordinator
from ei_framework.world.config import WorldConfig
from tests.learning.learnkit import FakeFleet, actions, learner

WORLD = WorldConfig()  # the reference map, 200 x 300 map units


def feature(name: str, **params):
    cls = STATE_FEATURES.get(name)
    return cls(build_params(cls, f"state[{name}]", params), WORLD)


def view(positions=None, headings=None, tasks=None):
    """The StateView members the built-in features read, and nothing else."""
    return SimpleNamespace(
        robot_positions=np.array(positions or [], float),
        robot_headings=np.array(headings or [], float),
        task_of=(tasks or []).__getitem__,
    )


def test_the_reference_map_is_200_by_300():
    assert (WORLD.map_width, WORLD.map_height) == (200.0, 300.0)


# Cells are 20 wide (200 / 10) and 75 high (300 / 4); cell = row * 10 + column.
@pytest.mark.parametrize(
    ("xy", "cell"),
    [
        ((0.0, 0.0), 0),
        ((19.99, 74.99), 0),
        ((20.0, 0.0), 1),
        ((105.0, 80.0), 15),  # column 5, row 1
        ((199.9, 299.9), 39),
        ((55.0, 230.0), 32),  # column 2, row 3
        ((200.0, 300.0), 39),  # on the far edges: clamped into the last cell
        ((250.0, -10.0), 9),  # beyond x, below y: clamped
        ((-5.0, 310.0), 30),
    ],
)
def test_position_cell_on_a_ten_by_four_grid(xy, cell):
    position = feature("position", x_cells=10, y_cells=4)
    assert position.size == 40
    assert position.observe(0, view(positions=[xy])) == cell


@pytest.mark.parametrize(
    ("heading", "bin_"),
    [
        (-math.pi, 0),
        (0.0, 20),
        (math.pi - 1e-9, 39),  # just below pi (one ulp below rounds onto -pi + 2 pi: the same direction)
        (math.pi, 0),  # pi is -pi
        (-1e-9, 19),
        (2 * math.pi / 40 * 1.5, 21),  # one and a half bins above 0
        (-math.pi / 2, 10),
        (math.pi / 2, 30),
        (3 * math.pi / 2, 10),  # wraps to -pi / 2
    ],
)
def test_heading_bins(heading, bin_):
    h = feature("heading", bins=40)
    assert h.size == 40
    assert h.observe(0, view(headings=[heading])) == bin_


def test_task_kinds_and_roam_between_tasks():
    t = feature("task")
    kinds = list(TaskKind)
    assert t.size == len(kinds) == 4
    tasks = [SimpleNamespace(kind=k) for k in kinds] + [None]
    v = view(tasks=tasks)
    assert [t.observe(r, v) for r in range(len(kinds))] == list(range(len(kinds)))
    assert t.observe(len(kinds), v) == kinds.index(TaskKind.ROAM)


def _coordinator(features, v):
    fleet = FakeFleet(3)
    q = learner("multistate_q", actions("north(500ms)"), robots=3, states=4000)
    return Coordinator([SimpleNamespace(reflex=lambda t: None)], q, None, features, v, fleet)


def test_coordinator_combines_features_in_mixed_radix():
    features = [feature("position"), feature("heading"), feature("task")]
    tasks = [SimpleNamespace(kind=TaskKind.STORE), None, SimpleNamespace(kind=TaskKind.DELIVER)]
    v = view(
        positions=[(105.0, 80.0), (199.9, 299.9), (0.0, 0.0)],
        headings=[0.0, math.pi - 1e-9, -math.pi],
        tasks=tasks,
    )
    c = _coordinator(features, v)
    store, roam, deliver = (
        list(TaskKind).index(k) for k in (TaskKind.STORE, TaskKind.ROAM, TaskKind.DELIVER)
    )
    # ((cell * 40) + heading bin) * 4 + task kind
    assert c.state_of(0) == (15 * 40 + 20) * 4 + store
    assert c.state_of(1) == (39 * 40 + 39) * 4 + roam
    assert c.state_of(2) == (0 * 40 + 0) * 4 + deliver
    sizes = 40 * 40 * 4
    assert all(0 <= c.state_of(r) < sizes for r in range(3))


def test_coordinator_state_order_follows_the_configured_order():
    v = view(positions=[(105.0, 80.0)], headings=[0.0])
    assert _coordinator([feature("position"), feature("heading")], v).state_of(0) == 15 * 40 + 20
    assert _coordinator([feature("heading"), feature("position")], v).state_of(0) == 20 * 40 + 15


def test_no_features_is_state_zero():
    assert _coordinator([], view(positions=[(105.0, 80.0)])).state_of(0) == 0


# The kernel's features (a kernel learner's state) and the Python ones agree on every input: finite positions
# off the map are clamped into the nearest cell, any finite heading is wrapped, and what has no cell or bin
# (NaN, infinities) is refused by both -- never an undefined float-to-int cast.
KERNEL_POSITION = _kernel.StateFeature.position(10, 4, WORLD.map_width, WORLD.map_height)
KERNEL_HEADING = _kernel.StateFeature.heading(40)


@pytest.mark.parametrize(
    "xy",
    [(-5.0, 310.0), (250.0, -10.0), (1e300, -1e300), (-1e-300, 299.99999), (200.0, 300.0), (105.0, 80.0)],
)
def test_kernel_and_python_position_agree_off_the_map(xy):
    python = feature("position", x_cells=10, y_cells=4).observe(0, view(positions=[xy]))
    assert KERNEL_POSITION.value(xy[0], xy[1], 0.0, 0) == python


@pytest.mark.parametrize("heading", [-1e300, 1e300, -7.5, 100.0, math.pi, -math.pi, 3 * math.pi / 2])
def test_kernel_and_python_heading_agree_for_any_finite_heading(heading):
    python = feature("heading", bins=40).observe(0, view(headings=[heading]))
    assert KERNEL_HEADING.value(0.0, 0.0, heading, 0) == python


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_kernel_and_python_features_refuse_what_has_no_value(bad):
    with pytest.raises(ValueError, match="finite heading"):
        KERNEL_HEADING.value(0.0, 0.0, bad, 0)
    with pytest.raises((ValueError, OverflowError)):
        feature("heading", bins=40).observe(0, view(headings=[bad]))
    with pytest.raises(ValueError, match="finite centre"):
        KERNEL_POSITION.value(bad, 10.0, 0.0, 0)
    with pytest.raises((ValueError, OverflowError)):
        feature("position").observe(0, view(positions=[(bad, 10.0)]))


@pytest.mark.parametrize("task", [-5, -1, 3, 1000])
def test_the_kernel_task_feature_refuses_a_state_outside_its_values(task):
    kernel_task = _kernel.StateFeature.task(3)
    assert [kernel_task.value(0.0, 0.0, 0.0, t) for t in range(3)] == [0, 1, 2]
    with pytest.raises(ValueError, match=r"task state in \[0, values\)"):
        kernel_task.value(0.0, 0.0, 0.0, task)
