"""Shared builders for the simulation tests: a RunSpec with the reference plugins and short runs."""

from __future__ import annotations

from typing import Any

import numpy as np

from ei_framework import _kernel
from ei_framework.api import ALLOCATORS, METHODS, build_params
from ei_framework.sim.motion import MotionConfig
from ei_framework.sim.run_spec import PluginChoice, RunSpec
from ei_framework.sim.telemetry import TIMELINE_BIN_S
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


def run_capturing_chunks(sim: Any) -> tuple[dict[str, Any], list[np.ndarray]]:
    """Run ``sim`` to the end, keeping every kernel-log chunk it drains."""
    chunks: list[np.ndarray] = []
    sim.log_listener = chunks.append
    return sim.run(), chunks


def comparable(summary: dict[str, Any], *also: str) -> dict[str, Any]:
    """A run summary without the fields that may legitimately differ between identical runs (and ``also``).

    ``wall_seconds`` is timing; ``config`` echoes how the run was asked for, which two equivalent runs
    may spell differently (``use_reflexes``, say).
    """
    left_out = {"wall_seconds", "config", *also}
    return {k: v for k, v in summary.items() if k not in left_out}


def whole_run_tables(chunks, n_robots, coordinator, window_start, end):
    """mean_cost_window, per_action_window and the timeline, from the whole run's events at once.

    The unbounded reference for the streaming telemetry: every decision point and manoeuvre end of the run
    (``chunks``, the drained log), sorted by robot at the end, every episode costed, masked per bin and
    action. ``coordinator`` must have traced its decisions if it decided in Python.
    """
    log = np.concatenate(chunks)
    kind = log["kind"]
    is_start = (kind == _kernel.CONFLICT) | (kind == _kernel.BLOCKED)
    keep = is_start | (kind == _kernel.MANOEUVRE_DONE)
    robot = log["robot"][keep].astype(np.int64)
    time = log["time"][keep]
    start = is_start[keep]
    action = log["action"][keep]
    order = np.argsort(robot, kind="stable")
    robot, time, start, action = robot[order], time[order], start[order], action[order]
    i = np.flatnonzero(start[:-2] & ~start[1:-1] & start[2:])
    i = i[(robot[i] == robot[i + 1]) & (robot[i] == robot[i + 2])]
    ep_robot, ep_time = robot[i], time[i]
    costs = coordinator.reward.costs(time[i + 1] - time[i], time[i + 2] - time[i + 1])
    if coordinator.reflex_action is not None:
        actions = np.full(len(i), coordinator.reflex_action)
    elif coordinator.kernel_learner:
        actions = action[i].astype(np.int64)
    else:
        # A robot's k-th episode is its k-th decision: align by (robot, rank).
        decided = np.array(coordinator.decision_robots, dtype=np.int64)
        order = np.lexsort((np.array(coordinator.decision_times), decided))
        decided_actions = np.array(coordinator.decision_actions, dtype=np.int64)[order]
        first_decision = np.searchsorted(decided[order], np.arange(n_robots))
        rank = np.arange(len(ep_robot)) - np.searchsorted(ep_robot, ep_robot)
        actions = decided_actions[first_decision[ep_robot] + rank]
    labels = coordinator.learner.actions.labels

    def table(mask):
        out = {}
        for a, label in enumerate(labels):
            m = mask & (actions == a)
            if m.any():
                out[label] = {"chosen": int(m.sum()), "mean_cost": float(costs[m].mean())}
        return out

    in_window = ep_time > window_start
    return {
        "mean_cost_window": float(costs[in_window].mean()) if in_window.any() else None,
        "per_action_window": table(in_window),
        "timeline": [
            {"t0_s": float(t0), "actions": table((ep_time >= t0) & (ep_time < t0 + TIMELINE_BIN_S))}
            for t0 in np.arange(0.0, end, TIMELINE_BIN_S)
        ],
    }
