"""Grouping runs into the points of a figure without ever averaging different settings together.

A run's *settings* are its whole resolved configuration except what does not change a replication's
result (the seed and the job's bookkeeping: ``resume.VOLATILE_KEYS``). A figure's line is the runs of one
label (``original``, ``stateless_q(paper_base)``) whose settings agree on everything but the x axis; a point
is the runs of one line at one x. When one label holds runs of several settings -- a ``duration=60`` job
written into a folder of ``duration=120`` ones -- the report either splits the label into one line per
setting, labelled with the keys that differ, or refuses, naming them.
"""

from __future__ import annotations

import json
import math
import statistics
from collections import defaultdict
from dataclasses import dataclass, field
from typing import Any

SETTINGS = "_settings"
"""The row key holding a run's settings (flattened config without volatile keys); not a table column."""

MIXED_CHOICES = ("split", "refuse")
ERROR_CHOICES = ("sd", "se")
ERROR_TEXT = {
    "sd": "one standard deviation over the seeds",
    "se": "one standard error of the mean (sd / sqrt(seeds))",
}


class MixedSettingsError(ValueError):
    """One line of a report would mix runs of different settings."""


@dataclass
class Series:
    """One line of a figure: a label, the settings its runs share, and the metric per x.

    Attributes:
        label: The line's name in the legend and the table.
        settings: Flattened config shared by every run of the line, x excluded.
        points: ``{x: [(seed, metric value), ...]}``, x ascending.
    """

    label: str
    settings: dict[str, Any]
    points: dict[Any, list[tuple[int, float]]] = field(default_factory=dict)


@dataclass(frozen=True)
class Stat:
    """Mean, spread and count of one point."""

    mean: float
    sd: float
    n: int

    @property
    def se(self) -> float:
        """Standard error of the mean."""
        return self.sd / math.sqrt(self.n)

    def error(self, kind: str) -> float:
        """The error bar of ``kind`` (``sd`` or ``se``)."""
        return self.sd if kind == "sd" else self.se


def stat(values: list[float]) -> Stat:
    """Mean and sample standard deviation (0 for a single value)."""
    sd = statistics.stdev(values) if len(values) > 1 else 0.0
    return Stat(statistics.fmean(values), sd, len(values))


def _numeric(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool) and math.isfinite(value)


def numeric_columns(rows: list[dict[str, Any]], settings: bool) -> list[str]:
    """Columns numeric in every row: config keys (``settings=True``) or results (``False``)."""
    if not rows:
        return []
    names = set(rows[0]) - {SETTINGS}
    for row in rows:
        names &= set(row)
    chosen = []
    for name in sorted(names):
        in_settings = name in rows[0][SETTINGS]
        if in_settings == settings and all(_numeric(row[name]) for row in rows):
            chosen.append(name)
    return chosen


def check_axes(rows: list[dict[str, Any]], x: str, metric: str) -> None:
    """Refuse an x that is not a numeric setting or a metric that is not a numeric result, listing both."""
    xs = numeric_columns(rows, settings=True)
    if x not in xs:
        raise ValueError(f"--x {x}: not a numeric setting of every run; allowed: {', '.join(xs)}")
    metrics = numeric_columns(rows, settings=False)
    if metric not in metrics:
        allowed = ", ".join(metrics)
        raise ValueError(f"--metric {metric}: not a numeric result of every run; allowed: {allowed}")


def _key(settings: dict[str, Any], x: str) -> str:
    return json.dumps({k: v for k, v in settings.items() if k != x}, sort_keys=True)


def differing_keys(settings: list[dict[str, Any]]) -> list[str]:
    """Keys whose values are not the same in every one of ``settings`` (missing counts as a value)."""
    keys = set().union(*settings)
    return sorted(k for k in keys if len({json.dumps(s.get(k)) for s in settings}) > 1)


def group_series(
    rows: list[dict[str, Any]], x: str = "robots", metric: str = "letters_placed_window", mixed: str = "split"
) -> list[Series]:
    """The lines of a figure, labels in order of first appearance; sets each row's ``line`` column.

    Raises:
        MixedSettingsError: ``mixed="refuse"`` and a label holds runs of several settings.
    """
    by_label: dict[str, dict[str, list[dict[str, Any]]]] = defaultdict(lambda: defaultdict(list))
    for row in rows:
        by_label[row["label"]][_key(row[SETTINGS], x)].append(row)
    series: list[Series] = []
    for label, groups in by_label.items():
        shared = [{k: v for k, v in group[0][SETTINGS].items() if k != x} for group in groups.values()]
        differ = differing_keys(shared) if len(groups) > 1 else []
        if differ and mixed == "refuse":
            seen = {k: ", ".join(sorted({json.dumps(s.get(k)) for s in shared})) for k in differ}
            values = "; ".join(f"{k} = {v}" for k, v in seen.items())
            raise MixedSettingsError(
                f"line {label!r} holds runs of {len(groups)} different settings ({values}); "
                "report them from separate folders, or let ei-report split them (--mixed split)"
            )
        for settings, group in zip(shared, groups.values(), strict=True):
            name = label
            if differ:
                name += " [" + ", ".join(f"{k}={json.dumps(settings.get(k))}" for k in differ) + "]"
            line = Series(name, settings)
            points: dict[Any, list[tuple[int, float]]] = defaultdict(list)
            for row in group:
                row["line"] = name
                points[row[x]].append((int(row["seed"]), float(row[metric])))
            line.points = {k: sorted(points[k]) for k in sorted(points)}
            series.append(line)
    return series


def mixed_warnings(series: list[Series]) -> list[str]:
    """One sentence per label that was split into several lines."""
    counts: dict[str, int] = defaultdict(int)
    for line in series:
        counts[line.label.split(" [")[0]] += 1
    return [
        f"ei-report: line {label!r} holds runs of {n} different settings; drawn as {n} separate lines "
        "(labelled with the keys that differ)"
        for label, n in counts.items()
        if n > 1
    ]


def _span(values: list[Any], unit: str = "") -> str:
    distinct = sorted(set(values))
    if len(distinct) == 1:
        return f"{distinct[0]:g}{unit}"
    return f"{distinct[0]:g}-{distinct[-1]:g}{unit} (varies by line)"


def caption(series: list[Series], metric: str, error: str) -> str:
    """What a reader needs to trust the figure: duration, window, seeds per point, what the bars are."""
    durations = [s.settings.get("duration") for s in series if _numeric(s.settings.get("duration"))]
    windows = [s.settings.get("window") for s in series if _numeric(s.settings.get("window"))]
    counts = [len(values) for s in series for values in s.points.values()]
    seeds = sorted({seed for s in series for values in s.points.values() for seed, _ in values})
    parts = [f"Mean {metric} per point; error bars: {ERROR_TEXT[error]}."]
    warmups = [float(s.settings["warmup"]) for s in series if _numeric(s.settings.get("warmup"))]
    if durations and windows:
        warm = ""
        if any(w > 0 for w in warmups):
            warm = f" after an unmeasured warm-up of {_span(warmups, ' s')}"
        last = _span(windows, " s")
        parts.append(f"Runs of {_span(durations, ' s')}{warm}, measured over the last {last}.")
    per_point = f"{counts[0]}" if len(set(counts)) == 1 else f"{min(counts)}-{max(counts)}"
    parts.append(f"{per_point} seeds per point (seeds {seeds[0]}..{seeds[-1]}).")
    return " ".join(parts)


def point_rows(series: list[Series], x: str, metric: str) -> list[dict[str, Any]]:
    """The plotted points as table rows: line, x, n, mean, sd, se, seeds, then the line's settings."""
    out = []
    for line in series:
        for value, runs in line.points.items():
            s = stat([v for _, v in runs])
            row: dict[str, Any] = {"line": line.label, x: value, "metric": metric, "n": s.n}
            row.update({"mean": s.mean, "sd": s.sd, "se": s.se, "seeds": json.dumps([k for k, _ in runs])})
            row.update({k: v for k, v in line.settings.items() if k not in row})
            out.append(row)
    return out
