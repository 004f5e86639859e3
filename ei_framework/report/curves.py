"""Curves over simulated time from the records' timelines: letters placed, mean EI, and each action's share.

Every record's ``letters_timeline`` holds the letters placed in each bin of ``letters_timeline_bin_s``
simulated seconds, and a learning run's ``learning.timeline`` how often each action was chosen per bin and
its mean EI cost. A curve is one line of the report at one fleet size (the runs of one whole setting but the
seed, as for the figure); each point is the mean over its seeds of the per-run value, with a band of one
standard deviation.
"""

from __future__ import annotations

import math
import textwrap
from collections import defaultdict
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ei_framework.report.series import SETTINGS, differing_keys, stat
from ei_framework.report.table import load_records, row_of

MAX_SHARE_PANELS = 6


@dataclass
class Curve:
    """The runs of one setting: per bin start, each run's letters placed, mean EI and action shares."""

    label: str
    robots: int
    bin_s: float
    actions: list[str]
    letters: dict[float, list[float]] = field(default_factory=lambda: defaultdict(list))
    ei: dict[float, list[float]] = field(default_factory=lambda: defaultdict(list))
    shares: dict[str, dict[float, list[float]]] = field(default_factory=dict)
    seeds: list[int] = field(default_factory=list)


def bin_values(
    timeline: list[dict[str, Any]], actions: list[str]
) -> list[tuple[float, float, dict[str, float]]]:
    """Per bin with choices: (start s, choice-weighted mean EI, {action: share of the bin's choices})."""
    out = []
    for entry in timeline:
        table = entry["actions"]
        chosen = sum(cell["chosen"] for cell in table.values())
        if not chosen:
            continue
        ei = sum(cell["chosen"] * cell["mean_cost"] for cell in table.values()) / chosen
        shares = {a: table.get(a, {"chosen": 0})["chosen"] / chosen for a in actions}
        out.append((float(entry["t0_s"]), ei, shares))
    return out


def _has_timeline(record: dict[str, Any]) -> bool:
    return bool(record.get("letters_timeline") or (record.get("learning") or {}).get("timeline"))


def _bin_s(record: dict[str, Any]) -> float:
    learning = record.get("learning") or {}
    return float(record.get("letters_timeline_bin_s") or learning["timeline_bin_s"])


def learning_curves(root: Path) -> list[Curve]:
    """One curve per line and fleet size of the runs under ``root``; different settings never share one."""
    groups: dict[tuple[str, str], list[tuple[dict[str, Any], dict[str, Any]]]] = defaultdict(list)
    for job, record in load_records(root):
        if not _has_timeline(record):
            continue
        row = row_of(record, job)
        key = repr(sorted((k, repr(v)) for k, v in row[SETTINGS].items()))
        groups[(row["label"], key)].append((row, record))
    by_label: dict[str, list[list[tuple[dict[str, Any], dict[str, Any]]]]] = defaultdict(list)
    for (label, _), members in groups.items():
        by_label[label].append(members)
    curves = []
    for label, sets in by_label.items():
        # Robot counts tell curves of one line apart; any other difference is named in the label.
        shared = [{k: v for k, v in m[0][0][SETTINGS].items() if k != "robots"} for m in sets]
        differ = differing_keys(shared) if len(sets) > 1 else []
        for settings, members in zip(shared, sets, strict=True):
            name = label + (
                " [" + ", ".join(f"{k}={settings.get(k)}" for k in differ) + "]" if differ else ""
            )
            first = members[0][1]
            learning = first.get("learning") or {}
            curve = Curve(name, int(first["robots"]), _bin_s(first), list(learning.get("actions") or []))
            curve.shares = {a: defaultdict(list) for a in curve.actions}
            for _, record in sorted(members, key=lambda m: m[1]["seed"]):
                curve.seeds.append(int(record["seed"]))
                for k, placed in enumerate(record.get("letters_timeline") or []):
                    curve.letters[k * curve.bin_s].append(float(placed))
                timeline = (record.get("learning") or {}).get("timeline") or []
                for t0, ei, shares in bin_values(timeline, curve.actions):
                    curve.ei[t0].append(ei)
                    for action, share in shares.items():
                        curve.shares[action][t0].append(share)
            curves.append(curve)
    return curves


def _name(curve: Curve, several_sizes: bool) -> str:
    return f"{curve.label}, {curve.robots} robots" if several_sizes else curve.label


def curves_caption(curves: list[Curve]) -> str:
    """Bin width, seeds per curve and what the bands are."""
    counts = sorted({len(c.seeds) for c in curves})
    per_curve = f"{counts[0]}" if len(counts) == 1 else f"{counts[0]}-{counts[-1]}"
    bins = sorted({c.bin_s for c in curves})
    return (
        f"Per {'/'.join(f'{b:g}' for b in bins)}-s bin: the mean over seeds of each run's letters placed in "
        f"the bin, of its mean EI (cost of a conflict's resolution, lower is better) and of each action's "
        f"share of the run's choices; bands: one standard deviation over the seeds. {per_curve} seeds per "
        f"curve."
    )


def draw_curves(root: Path, path: Path) -> str:
    """Draw the learning curves of ``root`` into ``path`` (PNG); returns the caption.

    Raises:
        ValueError: No record under ``root`` has a timeline (records written before letters timelines,
            with no learning).
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    curves = learning_curves(root)
    if not curves:
        raise ValueError(f"no record under {root} has a letters or learning timeline")
    learning = [c for c in curves if len(c.actions) > 1][:MAX_SHARE_PANELS]
    several_sizes = len({c.robots for c in curves}) > 1
    # Panels over every curve that has the data: letters placed, then mean EI; then one per learning curve.
    overlays = [
        (attr, title, ylabel)
        for attr, title, ylabel in (
            ("letters", "letters placed over time", f"letters placed per {curves[0].bin_s:g} s"),
            ("ei", "mean EI over time", "mean EI (cost)"),
        )
        if any(getattr(c, attr) for c in curves)
    ]
    rows = len(overlays) + len(learning)
    fig, axes = plt.subplots(rows, 1, figsize=(8, 3.0 * rows + 0.6), squeeze=False, sharex=True)
    colours = plt.get_cmap("tab10")
    for panel, (attr, title, ylabel) in zip(axes, overlays, strict=False):
        ax = panel[0]
        for k, curve in enumerate(curves):
            values = getattr(curve, attr)
            if values:
                _band(ax, values, curve.bin_s, _name(curve, several_sizes), colours(k % colours.N))
        ax.set_ylabel(ylabel)
        ax.set_title(title)
        ax.legend(fontsize="x-small")
    for panel, curve in zip(axes[len(overlays) :], learning, strict=False):
        ax = panel[0]
        for k, action in enumerate(curve.actions):
            _band(ax, curve.shares[action], curve.bin_s, action, colours(k % colours.N))
        ax.set_ylim(0, 1)
        ax.set_ylabel("share of choices")
        ax.set_title(f"choices of {_name(curve, several_sizes)}")
        ax.legend(fontsize="x-small", ncol=2)
    for panel in axes:
        panel[0].grid(alpha=0.3)
    axes[-1][0].set_xlabel("simulated time (s, bin centre)")
    text = curves_caption(curves)
    fig.text(0.01, 0.005, "\n".join(textwrap.wrap(text, 125)), fontsize=7, va="bottom", ha="left")
    fig.tight_layout(rect=(0, 0.04, 1, 1))
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return text


def _band(ax: Any, values: dict[float, list[float]], bin_s: float, label: str, colour: Any) -> None:
    starts = sorted(values)
    stats = [stat(values[t]) for t in starts]
    centres = [t + bin_s / 2 for t in starts]
    means = [s.mean for s in stats]
    ax.plot(centres, means, marker="o", markersize=3, label=label, color=colour)
    low = [s.mean - s.sd for s in stats]
    high = [s.mean + s.sd for s in stats]
    if any(not math.isclose(a, b) for a, b in zip(low, high, strict=True)):
        ax.fill_between(centres, low, high, alpha=0.15, color=colour)
