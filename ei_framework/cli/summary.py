"""The short human summary ``ei-run`` prints after a job."""

from __future__ import annotations

import statistics
from collections.abc import Sequence
from typing import Any


def _mean_sd(values: Sequence[float]) -> str:
    if len(values) == 1:
        return f"{values[0]:g}"
    return f"{statistics.fmean(values):.1f} ± {statistics.stdev(values):.1f}"


def _warmup(record: dict[str, Any]) -> str:
    warmup = record.get("warmup_seconds", 0.0)
    return f" after a {warmup:g}-s warm-up" if warmup > 0 else ""


def format_summary(records: Sequence[dict[str, Any]]) -> str:
    """A few lines: what ran, the paper's measure, and the costs of the run."""
    first = records[0]
    seeds = [r["seed"] for r in records]
    lines = [
        f"ei-run: {first['robots']} robots, method {first['method']}, allocator {first['allocator']}, "
        f"{first['sim_seconds']:g} s measured{_warmup(first)} (window: last {first['window_seconds']:g} s), "
        f"seeds {seeds[0]}..{seeds[-1]}",
        f"  letters placed (window): {_mean_sd([r['letters_placed_window'] for r in records])}"
        f"   total: {_mean_sd([r['letters_placed'] for r in records])}",
        f"  words completed (total): {_mean_sd([r['words_completed'] for r in records])}",
        "  collisions (total): "
        + ", ".join(
            f"{k} {_mean_sd([r['collisions'][k] for r in records])}" for k in ("robot", "bucket", "wall")
        ),
        f"  conflicts (total): {_mean_sd([r['conflicts'] for r in records])}"
        f"   active share (window): {_mean_sd([round(r['active_share_window'], 3) for r in records])}",
    ]
    # The loop simulates the warm-up too, so the speed counts it.
    sim = sum(r["sim_seconds"] + r.get("warmup_seconds", 0.0) for r in records)
    wall = sum(r["wall_seconds"] for r in records)
    lines.append(
        f"  speed: {sim / max(wall, 1e-9):,.0f} simulated s per wall s (loop only, {wall:.2f} s wall)"
    )
    return "\n".join(lines)
