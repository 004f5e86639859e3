"""Section 4.2.1: each method's parameter chosen by the area under its letters-vs-robots curve."""

from __future__ import annotations

import json
import statistics
from collections import defaultdict
from collections.abc import Sequence
from typing import Any

from ei_framework.report.series import SETTINGS, MixedSettingsError, differing_keys


def trapezoid(xs: Sequence[float], ys: Sequence[float]) -> float:
    """Area under the piecewise-linear curve through (xs, ys), xs ascending."""
    return sum((x1 - x0) * (y0 + y1) / 2 for x0, x1, y0, y1 in zip(xs, xs[1:], ys, ys[1:], strict=False))


def areas(rows: list[dict[str, Any]]) -> dict[str, dict[Any, tuple[float, list[int]]]]:
    """``{method: {parameter: (area, robot counts)}}`` over the fixed-method runs (mean letters per count).

    Raises:
        MixedSettingsError: One method and parameter holds runs of several settings (other than robots).
    """
    points: dict[str, dict[Any, dict[int, list[float]]]] = defaultdict(
        lambda: defaultdict(lambda: defaultdict(list))
    )
    settings: dict[tuple[str, Any], dict[str, dict[str, Any]]] = defaultdict(dict)
    for row in rows:
        parameter = row.get("method.duration_ms")
        if row.get("learner.name") != "fixed" or parameter in (None, ""):
            continue  # learners, and methods without a timing parameter such as original
        shared = {k: v for k, v in row.get(SETTINGS, {}).items() if k != "robots"}
        settings[(row["method.name"], parameter)][json.dumps(shared, sort_keys=True)] = shared
        points[row["method.name"]][parameter][int(row["robots"])].append(float(row["letters_placed_window"]))
    for (method, parameter), found in settings.items():
        if len(found) > 1:
            keys = ", ".join(differing_keys(list(found.values())))
            raise MixedSettingsError(
                f"{method} at {parameter} ms holds runs of {len(found)} different settings (differing in "
                f"{keys}); an area would average them: report them from separate folders"
            )
    result: dict[str, dict[Any, tuple[float, list[int]]]] = {}
    for method, by_parameter in points.items():
        result[method] = {}
        for parameter, curve in by_parameter.items():
            robots = sorted(curve)
            means = [statistics.fmean(curve[r]) for r in robots]
            result[method][parameter] = (trapezoid(robots, means), robots)
    return result


def format_areas(rows: list[dict[str, Any]]) -> str:
    """Per method: the area of each parameter's curve and the best parameter (largest area)."""
    lines = []
    for method, by_parameter in sorted(areas(rows).items()):
        ordered = sorted(by_parameter.items())
        best = max(ordered, key=lambda kv: kv[1][0])[0]
        counts = sorted({len(robots) for _, (_, robots) in ordered})
        lines.append(f"{method}: best parameter {best} ms")
        for parameter, (area, robots) in ordered:
            mark = "  <- best" if parameter == best else ""
            span = f"robots {robots[0]}..{robots[-1]}"
            lines.append(f"  {parameter} ms: area {area:,.0f} letters x robots over {span}{mark}")
        if len(counts) > 1:
            lines.append("  warning: the parameters cover different robot counts; areas are not comparable")
    return "\n".join(lines) if lines else "no fixed-method runs found"
