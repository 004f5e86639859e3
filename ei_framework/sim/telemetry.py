"""What learning did: per action, how often it was chosen and what it cost, overall and over time.

Costs are recomputed from the kernel's interval books (every episode's active and passive seconds) with the
run's reward, so the numbers are the same whether a conflict was decided in Python, by a kernel reflex or by
the kernel learner (whose choices come with its episodes, as the log's ``action`` column has them, and whose
greedy choices come from its own tables).

Episodes are costed and folded in as each log drain hands them over, so memory does not grow with the
run: a timeline bin keeps its episodes only until no robot can still start one in it, then becomes its
small table; only the measurement window's episodes are kept to the end (bounded by the window's length,
not the run's). Each table is computed from the same costs in the same order (by robot, then time) as a
computation over the whole run at once, so every mean is the same to the last bit.
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Callable
from typing import Any

import numpy as np
import numpy.typing as npt

from ei_framework.api.learning import Learner
from ei_framework.sim.coordinator import Coordinator

TIMELINE_BIN_S = 60.0

EpisodeListener = Callable[
    [
        npt.NDArray[np.int64],
        npt.NDArray[np.float64],
        npt.NDArray[np.float64],
        npt.NDArray[np.float64],
        npt.NDArray[np.int16],
        float,
    ],
    None,
]
"""Receives the episodes completed since the last drain (``IntervalBooks.drain_episodes``): (robot, conflict
time, active s, passive s, kernel action) sorted by robot and in time order per robot, and the time before
which no further episode can start."""

# (robot, cost, action) of some episodes, each robot's in time order.
_Episodes = tuple[npt.NDArray[np.int64], npt.NDArray[np.float64], npt.NDArray[np.int64]]


def _table(labels: tuple[str, ...], actions: np.ndarray, costs: np.ndarray) -> dict[str, dict[str, float]]:
    out: dict[str, dict[str, float]] = {}
    for a, label in enumerate(labels):
        mask = actions == a
        n = int(mask.sum())
        if n:
            out[label] = {"chosen": n, "mean_cost": float(costs[mask].mean())}
    return out


def _by_robot(parts: list[_Episodes]) -> _Episodes:
    """Chunks of episodes (in time order) as one set ordered by robot, each robot's in time order."""
    robot = np.concatenate([p[0] for p in parts])
    cost = np.concatenate([p[1] for p in parts])
    action = np.concatenate([p[2] for p in parts])
    order = np.argsort(robot, kind="stable")
    return robot[order], cost[order], action[order]


def timeline_bin(time: npt.NDArray[np.float64]) -> npt.NDArray[np.int64]:
    """Index k of the bin [k * TIMELINE_BIN_S, (k + 1) * TIMELINE_BIN_S) each time falls in, exactly."""
    k = np.floor(time / TIMELINE_BIN_S).astype(np.int64)
    k -= time < k * TIMELINE_BIN_S  # the division may round up across an edge...
    k += time >= (k + 1) * TIMELINE_BIN_S  # ...or down
    return k


def letters_timeline(placement_times: list[float], until_s: float) -> list[int]:
    """Letters placed in each timeline bin of [0, until_s): the letters-over-time curve of every run.

    Bins as the learning timeline's (``timeline_bin``), so both curves share an axis; a letter placed at
    ``until_s`` exactly (a run's last moment) counts in the last bin.
    """
    bins = max(1, math.ceil(until_s / TIMELINE_BIN_S))
    if not placement_times:
        return [0] * bins
    k = np.minimum(timeline_bin(np.asarray(placement_times, dtype=np.float64)), bins - 1)
    return [int(c) for c in np.bincount(k, minlength=bins)]


class LearningTelemetry:
    """Folds completed episodes into the ``learning`` object of a results record.

    Fed by :attr:`Simulation.on_episodes` at each log drain; :meth:`record` gives the object at the end of the
    run.
    """

    def __init__(self, coordinator: Coordinator, window_start_s: float) -> None:
        self.coordinator = coordinator
        self.labels: tuple[str, ...] = coordinator.learner.actions.labels
        self.window_start_s = window_start_s
        # Start of the measured period (the end of a warm-up): earlier episodes are not reported, and the
        # timeline's bins count from here.
        self.origin_s = 0.0
        self._open_bins: dict[int, list[_Episodes]] = {}
        self._bins: dict[int, dict[str, dict[str, float]]] = {}
        self._window: list[_Episodes] = []

    def add(
        self,
        robot: npt.NDArray[np.int64],
        time: npt.NDArray[np.float64],
        active: npt.NDArray[np.float64],
        passive: npt.NDArray[np.float64],
        kernel_action: npt.NDArray[np.int16],
        settled_s: float,
    ) -> None:
        """Cost and file the episodes of one chunk; close the bins no episode can still start in."""
        if len(robot):
            costs = np.asarray(self.coordinator.reward.costs(active, passive), dtype=np.float64)
            actions = self._actions(robot, kernel_action)  # also for the warm-up's: they consume decisions
            if self.origin_s > 0.0:
                measured = time > self.origin_s
                robot, time, costs, actions = (
                    robot[measured],
                    time[measured],
                    costs[measured],
                    actions[measured],
                )
                time = time - self.origin_s
        if len(robot):
            bins = timeline_bin(time)
            # A chunk's episodes span a few bins; scanning that range avoids np.unique, whose first call in a
            # process imports numpy.ma (tens of milliseconds, a tenth of a short run).
            for k in range(int(bins.min()), int(bins.max()) + 1):
                mask = bins == k
                if not mask.any():
                    continue
                if k in self._bins:
                    raise RuntimeError(f"an episode at {time[mask][0]} s arrived after its bin was closed")
                self._open_bins.setdefault(k, []).append((robot[mask], costs[mask], actions[mask]))
            # Events are stamped with the end of their step; one at exactly the window start belongs to the
            # step that ended as the window opened, as the summary's window counts have it.
            in_window = time > self.window_start_s - self.origin_s
            if in_window.any():
                self._window.append((robot[in_window], costs[in_window], actions[in_window]))
        for k in [k for k in self._open_bins if (k + 1) * TIMELINE_BIN_S <= settled_s - self.origin_s]:
            self._close(k)

    def start_at(self, origin_s: float) -> None:
        """Forget the episodes so far and count from ``origin_s`` (the end of a warm-up)."""
        self.origin_s = origin_s
        self._open_bins.clear()
        self._bins.clear()
        self._window.clear()

    def _actions(self, robot: npt.NDArray[np.int64], kernel_action: npt.NDArray[np.int16]) -> np.ndarray:
        coordinator = self.coordinator
        if coordinator.reflex_action is not None:
            return np.full(len(robot), coordinator.reflex_action, dtype=np.int64)
        if coordinator.kernel_learner:
            return kernel_action.astype(np.int64)  # the kernel learner logged each choice with its conflict
        # Every conflict passed through Python, and a robot's k-th episode is its k-th conflict (only the
        # last conflict of each robot has no episode), so each episode takes its robot's oldest decision.
        pending: list[deque[int]] = coordinator.pending_actions
        actions = np.empty(len(robot), dtype=np.int64)
        for k, r in enumerate(robot.tolist()):
            if not pending[r]:
                raise RuntimeError(f"robot {r}: an episode with no decision in Python")
            actions[k] = pending[r].popleft()
        return actions

    def _close(self, k: int) -> None:
        _, costs, actions = _by_robot(self._open_bins.pop(k))
        self._bins[k] = _table(self.labels, actions, costs)

    def record(self, end_s: float) -> dict[str, Any]:
        """The ``learning`` object of a results record, for a run that ended at ``end_s``."""
        for k in list(self._open_bins):
            self._close(k)
        coordinator = self.coordinator
        labels = self.labels
        if self._window:
            _, costs, actions = _by_robot(self._window)
        else:
            costs, actions = np.zeros(0), np.zeros(0, dtype=np.int64)
        timeline = [
            {"t0_s": float(t0), "actions": self._bins.get(k, {})}
            for k, t0 in enumerate(np.arange(0.0, end_s - self.origin_s, TIMELINE_BIN_S))
        ]
        learner = coordinator.learner
        state = [coordinator.state_of(r) if learner.uses_state else 0 for r in range(learner.n_robots)]
        greedy = [coordinator.greedy_action(r, state[r]) for r in range(learner.n_robots)]
        final_greedy = {labels[a]: greedy.count(a) for a in sorted(set(greedy))}
        record: dict[str, Any] = {
            "learner": learner.plugin_name,
            "reward": coordinator.reward.plugin_name,
            "actions": list(labels),
            "mean_cost_window": float(costs.mean()) if len(costs) else None,
            "per_action_window": _table(labels, actions, costs),
            "timeline_bin_s": TIMELINE_BIN_S,
            "timeline": timeline,
            "final_greedy": final_greedy,
        }
        final_parameter = final_parameters(learner, coordinator.greedy_member)
        if final_parameter is not None:
            record["final_parameter"] = final_parameter
        return record


def final_parameters(
    learner: Learner, greedy_member: Callable[[int, int], int | None] | None = None
) -> dict[str, str] | None:
    """Per class, the member most robots would use now; None for a learner that does not choose members.

    The paper fixes each method's parameter at what learning converged to: the most common greedy member
    of each class across robots. ``greedy_member`` (robot, class -> action) reads the tables that learned,
    the kernel's when the kernel decided; by default the learner's own.
    """
    member_of = learner.greedy_member if greedy_member is None else greedy_member
    labels = learner.actions.labels
    chosen: dict[str, str] = {}
    for c, name in enumerate(learner.actions.classes):
        members = [member_of(r, c) for r in range(learner.n_robots)]
        known = [m for m in members if m is not None]
        if len(known) < len(members):
            return None
        chosen[name] = labels[max(set(known), key=known.count)]
    return chosen
