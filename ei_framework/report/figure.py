"""The paper's plot: a metric (letters placed in the window by default) against fleet size, one line each.

The caption under the axes says what a reader needs to judge the figure without the command line: the
run and window lengths, the seeds behind each point and what the error bars are.
"""

from __future__ import annotations

import textwrap
from pathlib import Path

from ei_framework.report.series import Series, caption, stat

LABELS = {
    "letters_placed_window": "letters placed (measurement window)",
    "letters_placed": "letters placed (whole run)",
    "robots": "robots",
}
MAX_LISTED_TICKS = 20


def axis_label(name: str) -> str:
    """A readable axis label for a column name."""
    return LABELS.get(name, name.replace("_", " "))


def integer_ticks(values: list[float]) -> list[int] | None:
    """The x values themselves as ticks when they are few whole numbers (robot counts), else None."""
    if len(values) <= MAX_LISTED_TICKS and all(float(v).is_integer() for v in values):
        return [int(v) for v in values]
    return None


def draw_figure(
    series: list[Series], path: Path, x: str, metric: str, error: str = "sd", title: str = ""
) -> str:
    """Mean ``metric`` vs ``x`` per line, ``error`` bars and a caption, saved as PNG; returns the caption."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.ticker import MaxNLocator

    text = caption(series, metric, error)
    fig, ax = plt.subplots(figsize=(8, 5.6))
    colours = plt.get_cmap("tab20" if len(series) > 10 else "tab10")
    for k, line in enumerate(series):
        xs = list(line.points)
        stats = [stat([v for _, v in line.points[value]]) for value in xs]
        ax.errorbar(
            xs,
            [s.mean for s in stats],
            yerr=[s.error(error) for s in stats],
            label=line.label,
            marker="o",
            markersize=3,
            capsize=3,
            color=colours(k % colours.N),
        )
    every_x = sorted({value for line in series for value in line.points})
    ticks = integer_ticks(every_x)
    if ticks is not None:
        ax.set_xticks(ticks)
    else:
        ax.xaxis.set_major_locator(MaxNLocator(integer=all(float(v).is_integer() for v in every_x)))
    ax.set_xlabel(axis_label(x))
    ax.set_ylabel(axis_label(metric))
    ax.set_title(title or f"{axis_label(metric)} against {axis_label(x)}")
    ax.grid(alpha=0.3)
    ax.legend(fontsize="small", ncol=2 if len(series) > 8 else 1)
    fig.text(0.01, 0.01, "\n".join(textwrap.wrap(text, 120)), fontsize=7, va="bottom", ha="left")
    fig.tight_layout(rect=(0, 0.07, 1, 1))
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return text
