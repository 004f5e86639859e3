"""``ei-report DIR``: every ``results.jsonl`` under DIR as one table, a markdown summary and the figure.

``ei-report DIR`` writes ``DIR/results.csv`` (and ``DIR/results.parquet`` when pyarrow is installed), prints
mean ± sd of letters placed in the window per line and robot count, and draws ``DIR/figure.png``.
``ei-report --auc DIR`` prints each fixed method's area under its curve per parameter and the best one
(paper section 4.2.1); ``ei-report --learned DIR`` prints what hierarchical learning converged to (4.2.2).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from ei_framework.report.auc import format_areas
from ei_framework.report.figure import draw_figure
from ei_framework.report.learned import format_learned
from ei_framework.report.table import load_rows, markdown_table, write_csv, write_parquet


def main(argv: list[str] | None = None) -> int:
    """Run ``ei-report`` with ``argv`` (default: the command line); returns the exit status."""
    parser = argparse.ArgumentParser(prog="ei-report", description=__doc__.splitlines()[0])
    parser.add_argument("dir", type=Path, help="a sweep folder such as multirun/fig2")
    parser.add_argument("--auc", action="store_true", help="area under curve per method and parameter")
    parser.add_argument("--learned", action="store_true", help="parameters hierarchical learning chose")
    parser.add_argument("--no-figure", action="store_true", help="do not draw figure.png")
    args = parser.parse_args(argv)

    rows = load_rows(args.dir)
    if not rows:
        print(f"ei-report: no results.jsonl under {args.dir}", file=sys.stderr)
        return 1
    if args.auc:
        print(format_areas(rows))
    if args.learned:
        print(format_learned(rows))
    if args.auc or args.learned:
        return 0

    csv_path = args.dir / "results.csv"
    write_csv(rows, csv_path)
    print(f"ei-report: {len(rows)} runs -> {csv_path}")
    parquet_path = args.dir / "results.parquet"
    if write_parquet(rows, parquet_path):
        print(f"ei-report: -> {parquet_path}")
    else:
        print("ei-report: pyarrow is not installed, so no Parquet file (pip install pyarrow)")
    print()
    print(markdown_table(rows))
    if not args.no_figure:
        figure = args.dir / "figure.png"
        draw_figure(rows, figure, title=args.dir.resolve().name)
        print(f"\nei-report: figure -> {figure}")
    return 0


def console() -> None:
    """Console-script entry point (``ei-report``)."""
    sys.exit(main())


if __name__ == "__main__":
    console()
