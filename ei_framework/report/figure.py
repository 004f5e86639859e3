"""The paper's plot: letters placed in the measurement window against fleet size, one line per method."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from ei_framework.report.table import by_line, mean_sd


def draw_figure(rows: list[dict[str, Any]], path: Path, title: str = "") -> None:
    """Mean letters placed (window) vs robots per line, error bars one standard deviation, saved as PNG."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    lines = by_line(rows)
    fig, ax = plt.subplots(figsize=(8, 5))
    colours = plt.get_cmap("tab20" if len(lines) > 10 else "tab10")
    for k, (label, points) in enumerate(lines.items()):
        robots = list(points)
        stats = [mean_sd(points[r]) for r in robots]
        ax.errorbar(
            robots,
            [m for m, _ in stats],
            yerr=[s for _, s in stats],
            label=label,
            marker="o",
            markersize=3,
            capsize=3,
            color=colours(k % colours.N),
        )
    ax.set_xlabel("robots")
    ax.set_ylabel("letters placed (measurement window)")
    ax.set_title(title)
    ax.grid(alpha=0.3)
    ax.legend(fontsize="small", ncol=2 if len(lines) > 8 else 1)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
