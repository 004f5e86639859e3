"""Shared builders for the simulation tests: a RunSpec with the reference plugins and short runs."""

from __future__ import annotations

from typing import Any

from ei_framework.api import ALLOCATORS, METHODS, build_params
from ei_framework.sim.motion import MotionConfig
from ei_framework.sim.run_spec import PluginChoice, RunSpec
from ei_framework.world.config import WorldConfig


def make_spec(
    *,
    world: WorldConfig | None = None,
    motion: MotionConfig | None = None,
    method: str = "original",
    method_params: dict[str, Any] | None = None,
    allocator: str = "simple",
    **fields: Any,
) -> RunSpec:
    """A RunSpec of the reference world with the named plugins; other RunSpec fields as keywords."""
    method_cls = METHODS.get(method)
    allocator_cls = ALLOCATORS.get(allocator)
    return RunSpec(
        world=world or WorldConfig(),
        motion=motion or MotionConfig(),
        allocator=PluginChoice(allocator, build_params(allocator_cls, "allocator", {})),
        method=PluginChoice(method, build_params(method_cls, "method", method_params or {})),
        **fields,
    )


def comparable(summary: dict[str, Any], *also: str) -> dict[str, Any]:
    """A run summary without the fields that may legitimately differ between identical runs (and ``also``).

    ``wall_seconds`` is timing; ``config`` echoes how the run was asked for, which two equivalent runs
    may spell differently (``use_reflexes``, say).
    """
    left_out = {"wall_seconds", "config", *also}
    return {k: v for k, v in summary.items() if k not in left_out}
