"""Section 4.2.2: the parameter hierarchical learning converged to for each method class."""

from __future__ import annotations

import json
from collections import Counter, defaultdict
from typing import Any


def learned_parameters(rows: list[dict[str, Any]]) -> dict[str, Counter[str]]:
    """``{class: Counter(label -> runs)}`` of each hierarchical run's ``learning.final_parameter``.

    Each run's entry is already the most common greedy choice across its robots; this counts runs.
    """
    counts: dict[str, Counter[str]] = defaultdict(Counter)
    for row in rows:
        final = row.get("learning.final_parameter")
        if not final:
            continue
        for name, label in json.loads(final).items():
            counts[name][label] += 1
    return dict(counts)


def window_choices(rows: list[dict[str, Any]]) -> dict[str, dict[str, tuple[int, float]]]:
    """``{class: {label: (times chosen, mean EI)}}`` in the window, summed over the hierarchical runs."""
    chosen: dict[str, dict[str, list[float]]] = defaultdict(lambda: defaultdict(lambda: [0, 0.0]))
    for row in rows:
        if not row.get("learning.final_parameter") or not row.get("learning.per_action_window"):
            continue
        for label, entry in json.loads(row["learning.per_action_window"]).items():
            if entry["chosen"]:
                total = chosen[label.split("(")[0]][label]
                total[0] += entry["chosen"]
                total[1] += entry["chosen"] * entry["mean_cost"]
    return {
        name: {label: (int(n), cost / n) for label, (n, cost) in members.items()}
        for name, members in chosen.items()
    }


def format_learned(rows: list[dict[str, Any]]) -> str:
    """Per class: the most common converged parameter across robots and seeds, and the runner-ups."""
    counts = learned_parameters(rows)
    if not counts:
        return "no hierarchical runs (learning.final_parameter) found"
    lines = []
    for name, counter in sorted(counts.items()):
        total = sum(counter.values())
        (best, n), *rest = counter.most_common()
        others = ", ".join(f"{label} {k}" for label, k in rest[:4])
        lines.append(f"{name}: {best} ({n}/{total} runs)" + (f"; then {others}" if others else ""))
    window = window_choices(rows)
    if window:
        lines.append("in the measurement window, summed over runs (times chosen, mean EI; top 3 by choices):")
        for name, members in sorted(window.items()):
            top = sorted(members.items(), key=lambda kv: -kv[1][0])[:3]
            cells = [f"{label} {n} x, EI {cost:.3f}" for label, (n, cost) in top]
            lines.append(f"  {name}: " + ", ".join(cells))
    return "\n".join(lines)
