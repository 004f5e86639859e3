"""The learning rows of bench_sim: what learning costs over the fixed ``original`` method at 100 robots.

Rows, all 100 robots on the reference map, 600 s, dt 1/60 s, same seed, each the median wall time of
``repeats`` runs (round-robin over the rows):

* ``fixed original (kernel reflex)``: the baseline, measured in the same run; conflicts never reach Python;
* ``fixed original (Python decisions)``: the same method decided in Python at every conflict: identical
  trajectories, so the difference is the pure cost of the Python decision path;
* ``stateless_q over [original]``: learning over a one-action set: still identical trajectories (the
  learner draws from its own stream), so the difference is the cost of a learning decision;
* ``stateless_q over paper_base`` and ``multistate_q over paper_base, state [position]``: the paper's
  configurations (the issue target); these change the robots' behaviour, hence the number of conflicts,
  so their time is compared per simulated second;
* ``hierarchical_q over paper_sweep``: Figures 5 and 8's learner, class then member over 64 actions.

Every learning row runs twice: decided by the kernel learner (the default) and on the Python path
(``use_kernel_learner=False``, the reference implementation), for comparison. The two paths draw the same
numbers from the same generator, so each pair has identical trajectories and differs only in time.

Cost per decision = (loop wall - baseline loop wall) / conflicts, for the rows with the baseline's
trajectories; for the others it is n/a.
"""

from __future__ import annotations

import dataclasses
import statistics
from typing import Any

from ei_framework.api import LEARNERS, STATE_FEATURES, build_params
from ei_framework.cli.run_config import configured_action_set
from ei_framework.sim.run_spec import PluginChoice, RunSpec
from ei_framework.sim.simulation import Simulation

LEARNING_TARGET = 1.30  # learning may cost at most 30 % over fixed original (issue target)


def _choice(registry: Any, name: str, kind: str, values: dict[str, Any] | None = None) -> PluginChoice:
    return PluginChoice(name, build_params(registry.get(name), kind, dict(values or {})))


def learning_specs(base: RunSpec) -> list[tuple[str, RunSpec, bool]]:
    """(label, spec, same trajectories as the baseline) per row; the first row is the baseline."""
    paper_base = configured_action_set("paper_base")
    stateless = _choice(LEARNERS, "stateless_q", "learner")
    multistate = _choice(LEARNERS, "multistate_q", "learner")
    hierarchical = _choice(LEARNERS, "hierarchical_q", "learner")
    paper_sweep = configured_action_set("paper_sweep")
    position = (_choice(STATE_FEATURES, "position", "state"),)
    learning = [
        ("stateless_q over [original]", dataclasses.replace(base, learner=stateless), True),
        (
            "stateless_q over paper_base",
            dataclasses.replace(base, learner=stateless, actions=paper_base, actions_name="paper_base"),
            False,
        ),
        (
            "multistate_q over paper_base, state [position]",
            dataclasses.replace(
                base, learner=multistate, actions=paper_base, actions_name="paper_base", state=position
            ),
            False,
        ),
        (
            "hierarchical_q over paper_sweep",
            dataclasses.replace(base, learner=hierarchical, actions=paper_sweep, actions_name="paper_sweep"),
            False,
        ),
    ]
    rows = [
        ("fixed original (kernel reflex)", base, True),
        ("fixed original (Python decisions)", dataclasses.replace(base, use_reflexes=False), True),
    ]
    for label, spec, same in learning:
        rows.append((f"{label}, kernel learner", spec, same))
        rows.append((f"{label}, Python path", dataclasses.replace(spec, use_kernel_learner=False), same))
    return rows


def _median_runs(specs: list[RunSpec], repeats: int) -> list[tuple[dict[str, Any], float]]:
    """Per spec, the record of its first run and the median loop wall time of ``repeats`` runs.

    The runs go round-robin over the specs, so that a slow spell of a shared machine hits every row
    alike instead of whichever row was running.
    """
    records: list[list[dict[str, Any]]] = [[] for _ in specs]
    for _ in range(repeats):
        for k, spec in enumerate(specs):
            records[k].append(Simulation(spec).run())
    return [(runs[0], statistics.median(r["wall_seconds"] for r in runs)) for runs in records]


def learning_table(base: RunSpec, repeats: int = 3) -> list[str]:
    """Markdown rows of the learning-overhead table."""
    header = [
        "configuration",
        "letters placed (window)",
        "conflicts",
        "Python decisions",
        "loop wall s",
        "sim-s / wall-s",
        "ratio to baseline",
        "cost per decision (us)",
        "target",
        "PASS/FAIL",
    ]
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    rows = learning_specs(base)
    measured = _median_runs([spec for _, spec, _ in rows], repeats)
    baseline_wall = measured[0][1]
    for (label, _, same), (record, wall) in zip(rows, measured, strict=True):
        ratio = wall / baseline_wall
        conflicts = record["conflicts"]
        per_decision = (wall - baseline_wall) / conflicts * 1e6 if same and ratio != 1 else None
        learning = label.startswith(("stateless_q", "multistate_q", "hierarchical_q"))
        verdict = ("PASS" if ratio <= LEARNING_TARGET else "FAIL") if learning else ""
        lines.append(
            "| "
            + " | ".join(
                [
                    label,
                    str(record["letters_placed_window"]),
                    f"{conflicts:,}",
                    f"{record['python_decisions']:,}",
                    f"{wall:.3f}",
                    f"{record['sim_seconds'] / wall:,.0f}",
                    f"{ratio:.2f}",
                    f"{per_decision:.2f}" if per_decision is not None else "n/a",
                    f"<= {LEARNING_TARGET:.2f}" if learning else "baseline" if ratio == 1 else "",
                    verdict,
                ]
            )
            + " |"
        )
    return lines
