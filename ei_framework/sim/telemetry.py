"""What learning did: per action, how often it was chosen and what it cost, overall and over time.

Costs are recomputed from the kernel's event log with the run's reward, so the numbers are the same
whether a conflict was decided in Python, by a kernel reflex or by the kernel learner (whose choices
are the log's ``action`` column and whose greedy choices come from its own tables).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ei_framework.api.learning import Learner
from ei_framework.sim.coordinator import Coordinator
from ei_framework.sim.intervals import IntervalBook

TIMELINE_BIN_S = 60.0


def _table(labels: tuple[str, ...], actions: np.ndarray, costs: np.ndarray) -> dict[str, dict[str, float]]:
    out: dict[str, dict[str, float]] = {}
    for a, label in enumerate(labels):
        mask = actions == a
        n = int(mask.sum())
        if n:
            out[label] = {"chosen": n, "mean_cost": float(costs[mask].mean())}
    return out


def learner_robots(coordinator: Coordinator) -> int:
    """Fleet size, as the learner knows it."""
    return coordinator.learner.n_robots


def learning_telemetry(
    coordinator: Coordinator, intervals: IntervalBook, window_start_s: float, end_s: float
) -> dict[str, Any]:
    """The ``learning`` object of a results record."""
    labels = coordinator.learner.actions.labels
    robot, time, active, passive = intervals.episodes()
    costs = coordinator.reward.costs(active, passive)
    if coordinator.reflex_action is not None:
        actions = np.full(len(robot), coordinator.reflex_action, dtype=np.int64)
    elif coordinator.kernel_learner:
        # The kernel learner logged each choice with its conflict event.
        actions = intervals.episode_actions()
    else:
        # Every conflict passed through Python, and a robot's k-th episode is its k-th conflict (only the
        # last conflict of each robot has no episode), so decisions and episodes align by (robot, rank).
        decided = np.array(coordinator.decision_robots, dtype=np.int64)
        order = np.lexsort((np.array(coordinator.decision_times), decided))
        decided_actions = np.array(coordinator.decision_actions, dtype=np.int64)[order]
        first_decision = np.searchsorted(decided[order], np.arange(learner_robots(coordinator)))
        first_episode = np.searchsorted(robot, robot)  # episodes are sorted by robot, then time
        rank = np.arange(len(robot)) - first_episode
        actions = decided_actions[first_decision[robot] + rank]
    # Events are stamped with the end of their step; one at exactly the window start belongs to the step
    # that ended as the window opened, as the summary's window counts have it.
    in_window = time > window_start_s
    timeline = []
    for t0 in np.arange(0.0, end_s, TIMELINE_BIN_S):
        mask = (time >= t0) & (time < t0 + TIMELINE_BIN_S)
        timeline.append({"t0_s": float(t0), "actions": _table(labels, actions[mask], costs[mask])})
    learner = coordinator.learner
    state = [coordinator.state_of(r) if learner.uses_state else 0 for r in range(learner.n_robots)]
    greedy = [coordinator.greedy_action(r, state[r]) for r in range(learner.n_robots)]
    final_greedy = {labels[a]: greedy.count(a) for a in sorted(set(greedy))}
    record: dict[str, Any] = {
        "learner": learner.plugin_name,
        "reward": coordinator.reward.plugin_name,
        "actions": list(labels),
        "mean_cost_window": float(costs[in_window].mean()) if in_window.any() else None,
        "per_action_window": _table(labels, actions[in_window], costs[in_window]),
        "timeline_bin_s": TIMELINE_BIN_S,
        "timeline": timeline,
        "final_greedy": final_greedy,
    }
    final_parameter = final_parameters(learner)
    if final_parameter is not None:
        record["final_parameter"] = final_parameter
    return record


def final_parameters(learner: Learner) -> dict[str, str] | None:
    """Per class, the member most robots would use now; None for a learner that does not choose members.

    The paper fixes each method's parameter at what learning converged to: the most common greedy member
    of each class across robots.
    """
    labels = learner.actions.labels
    chosen: dict[str, str] = {}
    for c, name in enumerate(learner.actions.classes):
        members = [learner.greedy_member(r, c) for r in range(learner.n_robots)]
        known = [m for m in members if m is not None]
        if len(known) < len(members):
            return None
        chosen[name] = labels[max(set(known), key=known.count)]
    return chosen
