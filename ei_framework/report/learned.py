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
    return "\n".join(lines)
