"""The core's warehouse state is the public views, and the built-in plugins need nothing beyond them.

The allocators and state features are run against a stand-in that forwards only what
:class:`~ei_framework.api.StateView` and :class:`~ei_framework.api.AllocatorView` declare (and, for the
world parts they return, only what their own views declare): any other attribute raises. The runs must
then be the runs of the real object, to the last bit.
"""

from __future__ import annotations

import contextlib
import dataclasses
import typing
from collections.abc import Iterator, Sequence
from typing import Any, Protocol

import pytest

from ei_framework.api import (
    ALLOCATORS,
    LEARNERS,
    STATE_FEATURES,
    AllocatorView,
    StateView,
    TaskAllocator,
    build_params,
)
from ei_framework.cli.run_config import configured_action_set
from ei_framework.sim.coordinator import Coordinator
from ei_framework.sim.run_spec import PluginChoice
from ei_framework.sim.simulation import Simulation
from tests.sim.simkit import comparable, make_spec


def members(view: type) -> dict[str, Any]:
    """Declared member -> its type (a property's return type; methods map to None)."""
    out: dict[str, Any] = {}
    for cls in reversed(view.__mro__):
        if cls in (object, Protocol, typing.Generic):
            continue
        for name, value in vars(cls).items():
            if name.startswith("_"):
                continue
            out[name] = typing.get_type_hints(value.fget)["return"] if isinstance(value, property) else None
    return out


class Restricted:
    """Forwards to ``inner`` only the members ``view`` declares, themselves restricted when they are views."""

    def __init__(self, inner: object, view: type) -> None:
        self._inner = inner
        self._view = view
        self._members = members(view)

    def __getattr__(self, name: str) -> Any:
        if name not in self._members:
            raise AttributeError(f"{name!r} is not part of {self._view.__name__}")
        value = getattr(self._inner, name)
        kind = self._members[name]
        if getattr(kind, "_is_protocol", False):
            return Restricted(value, kind)
        if typing.get_origin(kind) is Sequence and getattr(typing.get_args(kind)[0], "_is_protocol", False):
            return [Restricted(item, typing.get_args(kind)[0]) for item in value]
        return value


@contextlib.contextmanager
def restricted_plugins() -> Iterator[None]:
    """Allocators get a Restricted AllocatorView, state features a Restricted StateView."""
    allocator_init = TaskAllocator.__init__
    coordinator_init = Coordinator.__init__

    def allocator(self, params, view, rng):
        allocator_init(self, params, Restricted(view, AllocatorView), rng)

    def coordinator(self, actions, learner, reward, features, view, fleet, **options):
        coordinator_init(
            self, actions, learner, reward, features, Restricted(view, StateView), fleet, **options
        )

    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(TaskAllocator, "__init__", allocator)
        patch.setattr(Coordinator, "__init__", coordinator)
        yield


def test_the_core_state_is_an_allocator_view():
    sim = Simulation(make_spec(robots=5, duration_s=1.0, window_s=1.0))
    assert isinstance(sim.state, AllocatorView)
    assert isinstance(sim.state, StateView)
    assert sim.allocator.view is sim.state
    assert sim.coordinator.view is sim.state


def test_a_restricted_view_refuses_what_it_does_not_declare():
    sim = Simulation(make_spec(robots=5, duration_s=1.0, window_s=1.0))
    view = Restricted(sim.state, StateView)
    assert view.robot_count == 5
    assert view.inventory.capacity == sim.state.warehouse.inventory.capacity
    for name in ("fleet", "warehouse", "claim_delivery"):
        with pytest.raises(AttributeError, match="not part of StateView"):
            getattr(view, name)
    with pytest.raises(AttributeError, match="not part of InventoryView"):
        view.inventory.add  # noqa: B018
    with pytest.raises(AttributeError, match="not part of StationView"):
        view.word_stations[0].request  # noqa: B018


LEARNING = {
    "learner": PluginChoice("multistate_q", build_params(LEARNERS.get("multistate_q"), "learner", {})),
    "actions": configured_action_set("relative"),
    "actions_name": "relative",
    "state": tuple(
        PluginChoice(name, build_params(STATE_FEATURES.get(name), "state", {}))
        for name in ("position", "heading", "task")
    ),
}


@pytest.mark.parametrize(
    ("allocator", "params", "learning", "use_kernel_learner"),
    [
        ("simple", {}, False, True),
        ("greedy", {}, False, True),
        ("greedy", {"use_carried_bucket": False}, False, True),  # every carried bucket is stored
        ("greedy", {}, True, False),  # every feature observed in Python at every conflict
        ("simple", {}, True, True),  # the kernel learner; the task feature is observed at task changes
    ],
)
def test_the_builtin_plugins_need_only_the_views(allocator, params, learning, use_kernel_learner):
    fields: dict[str, Any] = dict(LEARNING) if learning else {}
    spec = make_spec(
        robots=20, duration_s=60.0, window_s=30.0, seed=5, use_kernel_learner=use_kernel_learner, **fields
    )
    choice = PluginChoice(allocator, build_params(ALLOCATORS.get(allocator), "allocator", params))
    spec = dataclasses.replace(spec, allocator=choice)
    plain = Simulation(spec)
    assert not isinstance(plain.allocator.view, Restricted)
    expected = comparable(plain.run())
    with restricted_plugins():
        restricted = Simulation(spec)
    assert isinstance(restricted.allocator.view, Restricted)
    assert isinstance(restricted.coordinator.view, Restricted)
    summary = comparable(restricted.run())
    assert summary["letters_placed"] > 0
    if learning:
        assert summary["python_decisions"] == (0 if use_kernel_learner else summary["conflicts"])
    assert summary == expected
