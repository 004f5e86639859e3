"""One tidy table of every run under a folder: one row per replication, every config value a column."""

from __future__ import annotations

import csv
import json
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

from ei_framework.cli.resume import comparable
from ei_framework.report.series import SETTINGS, group_series, stat
from ei_framework.results_file import read_records

RESULTS_NAME = "results.jsonl"
# Columns shown first in the CSV; the rest follow alphabetically.
LEADING = (
    "line",
    "label",
    "robots",
    "seed",
    "letters_placed_window",
    "letters_placed",
    "method",
    "learner.name",
    "actions.name",
    "method.name",
    "method.duration_ms",
    "world.gothru",
    "job",
)
# The learning telemetry is too nested for the table: it keeps these entries (dicts as JSON text).
LEARNING_COLUMNS = ("mean_cost_window", "final_parameter", "per_action_window")


def flatten(values: dict[str, Any], prefix: str = "") -> dict[str, Any]:
    """``{"world": {"gothru": True}}`` -> ``{"world.gothru": True}``; lists become JSON text."""
    flat: dict[str, Any] = {}
    for key, value in values.items():
        name = f"{prefix}{key}"
        if isinstance(value, dict):
            flat.update(flatten(value, name + "."))
        elif isinstance(value, list):
            flat[name] = json.dumps(value, sort_keys=True)
        else:
            flat[name] = value
    return flat


def line_label(record: dict[str, Any]) -> str:
    """The figure's line: the record's method label, marked when robots pass through each other."""
    world = record.get("config", {}).get("world", {})
    label = str(record["method"])
    if world.get("no_interaction"):
        return label + " no-interaction"
    return label + " GoThru" if world.get("gothru") else label


def row_of(record: dict[str, Any], job: str) -> dict[str, Any]:
    """The table row of one record: its config flattened, then its results (the replication's seed wins)."""
    row = flatten(record.get("config", {}))
    results = {k: v for k, v in record.items() if k not in ("config", "learning")}
    row.update(flatten(results))
    learning = record.get("learning") or {}
    for key in LEARNING_COLUMNS:
        if key in learning:
            value = learning[key]
            row[f"learning.{key}"] = json.dumps(value, sort_keys=True) if isinstance(value, dict) else value
    row["label"] = line_label(record)
    row["job"] = job
    row[SETTINGS] = flatten(comparable(record.get("config", {})))
    return row


REQUIRED: dict[str, type | tuple[type, ...]] = {
    "seed": int,
    "robots": int,
    "method": str,
    "letters_placed_window": (int, float),
}
"""Entries a record needs to be placed in the table and the figure."""


def _reportable(record: dict[str, Any]) -> bool:
    return all(
        isinstance(record.get(key), kind) and not isinstance(record.get(key), bool)
        for key, kind in REQUIRED.items()
    )


def load_records(root: Path, warn: Callable[[str], None] | None = None) -> list[tuple[str, dict[str, Any]]]:
    """Every record of every ``results.jsonl`` under ``root``, with its job folder relative to ``root``.

    One torn or odd file must not cost the whole report: lines that are not records, and records without
    an integer seed and robot count and a method label, are left out and reported through ``warn``
    (default: standard error), naming the file and how many.
    """
    root = Path(root)
    found: list[tuple[str, dict[str, Any]]] = []
    for path in sorted(root.rglob(RESULTS_NAME)):
        job = str(path.parent.relative_to(root))
        records, bad = read_records(path)
        good = [r for r in records if _reportable(r)]
        left_out = bad + len(records) - len(good)
        if left_out:
            message = f"ei-report: {path}: {left_out} line(s) are not complete results records; left out"
            (warn or (lambda text: print(text, file=sys.stderr)))(message)
        found.extend((job, record) for record in good)
    return found


def load_rows(root: Path) -> list[dict[str, Any]]:
    """The tidy table of ``root``: one row per run."""
    return [row_of(record, job) for job, record in load_records(root)]


def columns(rows: list[dict[str, Any]]) -> list[str]:
    """Every column any row has, the leading ones first (the settings are already columns of their own)."""
    present = set().union(*(row.keys() for row in rows)) - {SETTINGS} if rows else set()
    return [c for c in LEADING if c in present] + sorted(present - set(LEADING))


FORMULA_STARTS = ("=", "+", "-", "@", "\t", "\r")
"""A spreadsheet reads a cell beginning with one of these as a formula (CSV injection)."""


def spreadsheet_safe(value: Any) -> Any:
    """Text that a spreadsheet would run as a formula, prefixed with ``'`` so it shows as text.

    Only text is escaped: numbers (a negative one included) are written as numbers.
    """
    if isinstance(value, str) and value.startswith(FORMULA_STARTS):
        return "'" + value
    return value


def write_csv(rows: list[dict[str, Any]], path: Path) -> None:
    """The table as CSV (missing cells empty, formula-like text escaped)."""
    names = columns(rows)
    with Path(path).open("w", newline="", encoding="utf-8") as out:
        writer = csv.DictWriter(
            out, fieldnames=[spreadsheet_safe(n) for n in names], restval="", extrasaction="ignore"
        )
        writer.writeheader()
        writer.writerows({spreadsheet_safe(k): spreadsheet_safe(v) for k, v in row.items()} for row in rows)


def write_parquet(rows: list[dict[str, Any]], path: Path) -> bool:
    """The table as Parquet; False (nothing written) when pyarrow is not installed."""
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ImportError:
        return False
    names = columns(rows)
    data = {c: [row.get(c) for row in rows] for c in names}
    for name, values in data.items():
        kinds = {type(v) for v in values if v is not None}
        if len(kinds) > 1 and not kinds <= {int, float}:  # a column Parquet can't type: keep it as text
            data[name] = [None if v is None else str(v) for v in values]
    table = pa.table(data)
    pq.write_table(table, path)
    return True


def markdown_table(
    rows: list[dict[str, Any]], metric: str = "letters_placed_window", x: str = "robots", mixed: str = "split"
) -> str:
    """Mean ± sd (n runs) of ``metric`` per line (rows) and ``x`` value (columns), never mixing settings."""
    series = group_series(rows, x, metric, mixed)
    xs = sorted({value for line in series for value in line.points})
    out = [
        f"| line \\ {x} ({metric}) | " + " | ".join(f"{v:g}" for v in xs) + " |",
        "| --- |" + " ---: |" * len(xs),
    ]
    for line in series:
        cells = []
        for value in xs:
            if value in line.points:
                s = stat([v for _, v in line.points[value]])
                cells.append(f"{s.mean:.1f} ± {s.sd:.1f} ({s.n})")
            else:
                cells.append("")
        out.append(f"| {line.label} | " + " | ".join(cells) + " |")
    return "\n".join(out)
