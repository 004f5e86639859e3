"""``ei-report DIR``: every ``results.jsonl`` under DIR as one table, a markdown summary and the figure.

``ei-report DIR`` writes ``DIR/results.csv`` (one row per run; and ``DIR/results.parquet`` when pyarrow is
installed), prints mean ± sd of the metric per line and x value, and draws ``DIR/figure.png`` with a caption
and ``DIR/figure.csv`` (the plotted points with the settings of their line). Runs are grouped by their whole
configuration except the seed: a line that holds runs of several settings is split into labelled lines
(``--mixed split``, the default) or refused (``--mixed refuse``), never averaged.
``ei-report --auc DIR`` prints each fixed method's area under its curve per parameter and the best one
(paper section 4.2.1); ``ei-report --learned DIR`` prints what hierarchical learning converged to (4.2.2);
``ei-report --curves DIR`` draws ``DIR/curves.png``: mean EI and each action's share of the choices over
time, per line and fleet size, from the records' learning timelines.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from ei_framework.report.auc import format_areas
from ei_framework.report.learned import format_learned
from ei_framework.report.series import (
    ERROR_CHOICES,
    MIXED_CHOICES,
    check_axes,
    group_series,
    mixed_warnings,
    point_rows,
)
from ei_framework.report.table import load_rows, markdown_table, write_csv, write_parquet

USAGE_ERROR = 2


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="ei-report", description=__doc__.splitlines()[0])
    parser.add_argument("dir", type=Path, help="a sweep folder such as multirun/fig2")
    parser.add_argument("--metric", default="letters_placed_window", help="result on the y axis")
    parser.add_argument("--x", default="robots", help="numeric setting on the x axis (default: robots)")
    parser.add_argument("--error", choices=ERROR_CHOICES, default="sd", help="error bars: sd or se")
    parser.add_argument(
        "--mixed",
        choices=MIXED_CHOICES,
        default="split",
        help="a line holding several settings: split it into labelled lines, or refuse",
    )
    parser.add_argument("--auc", action="store_true", help="area under curve per method and parameter")
    parser.add_argument("--learned", action="store_true", help="parameters hierarchical learning chose")
    parser.add_argument("--curves", action="store_true", help="learning curves over time (curves.png)")
    parser.add_argument("--no-figure", action="store_true", help="do not draw figure.png")
    return parser


def main(argv: list[str] | None = None) -> int:
    """Run ``ei-report`` with ``argv`` (default: the command line); returns the exit status."""
    args = _parser().parse_args(argv)
    rows = load_rows(args.dir)
    if not rows:
        print(f"ei-report: no results.jsonl under {args.dir}", file=sys.stderr)
        return 1
    if args.auc:
        try:
            print(format_areas(rows))
        except ValueError as error:  # MixedSettingsError
            print(f"ei-report: {error}", file=sys.stderr)
            return USAGE_ERROR
    if args.learned:
        print(format_learned(rows))
    if args.curves:
        return _curves(args)
    if args.auc or args.learned:
        return 0
    try:
        check_axes(rows, args.x, args.metric)
        series = group_series(rows, args.x, args.metric, args.mixed)
    except ValueError as error:  # MixedSettingsError included
        print(f"ei-report: {error}", file=sys.stderr)
        return USAGE_ERROR
    for warning in mixed_warnings(series):
        print(warning, file=sys.stderr)

    csv_path = args.dir / "results.csv"
    write_csv(rows, csv_path)
    print(f"ei-report: {len(rows)} runs -> {csv_path}")
    parquet_path = args.dir / "results.parquet"
    if write_parquet(rows, parquet_path):
        print(f"ei-report: -> {parquet_path}")
    else:
        print("ei-report: pyarrow is not installed, so no Parquet file (pip install pyarrow)")
    print()
    print(markdown_table(rows, args.metric, args.x, args.mixed))
    if not args.no_figure:
        from ei_framework.report.figure import draw_figure  # matplotlib only when drawing

        figure = args.dir / "figure.png"
        text = draw_figure(series, figure, args.x, args.metric, args.error)
        points = args.dir / "figure.csv"
        write_csv(point_rows(series, args.x, args.metric), points)
        print(f"\n{text}\nei-report: figure -> {figure} (its points and settings: {points})")
    return 0


def _curves(args: argparse.Namespace) -> int:
    from ei_framework.report.curves import draw_curves  # matplotlib only when drawing

    figure = args.dir / "curves.png"
    try:
        text = draw_curves(args.dir, figure)
    except ValueError as error:
        print(f"ei-report: {error}", file=sys.stderr)
        return USAGE_ERROR
    print(f"{text}\nei-report: curves -> {figure}")
    return 0


def console() -> None:
    """Console-script entry point (``ei-report``)."""
    sys.exit(main())


if __name__ == "__main__":
    console()
