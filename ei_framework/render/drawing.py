"""Top-down pictures of the warehouse in the style of the paper's Figure 1, as PNG stills and GIF clips.

Everything is drawn on a bare Agg canvas (no pyplot, no display, no global backend switch), so rendering
works on headless machines and inside test runs. The fixed scene is drawn once per figure; each frame
then only moves a few collections, which keeps a 120-frame GIF to a few seconds.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np
from matplotlib.animation import PillowWriter
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.cm import ScalarMappable
from matplotlib.collections import EllipseCollection, LineCollection
from matplotlib.colors import Normalize, to_rgba_array
from matplotlib.figure import Figure
from matplotlib.patches import Rectangle

from ei_framework.render.frames import Frame, Scene, snapshot

if TYPE_CHECKING:
    from ei_framework.sim.simulation import Simulation

SIZE_PX = (480, 720)
"""Default picture size, width x height pixels: the map's 2:3 aspect plus room for title and colour bar."""

DPI = 100
FILL_COLOURS = "YlGnBu"  # light = empty, dark = full; stays readable in grey print
CARRIED_EDGE = "crimson"
WORD_STATION_COLOUR = "tab:green"
LETTER_STATION_COLOUR = "tab:orange"
ROBOT_COLOUR = "black"
ROBOT_DRAWN_RADIUS = 0.55
"""Robots are drawn at this fraction of their radius so that the bucket a robot carries stays visible."""


class _Picture:
    """One figure of a scene, with the artists that frames update."""

    def __init__(self, scene: Scene, size_px: tuple[int, int]) -> None:
        width_px, height_px = size_px
        self.figure = Figure(figsize=(width_px / DPI, height_px / DPI), dpi=DPI)
        FigureCanvasAgg(self.figure)
        ax = self.figure.add_axes((0.07, 0.12, 0.87, 0.82))
        ax.set_xlim(0, scene.width)
        ax.set_ylim(0, scene.height)
        ax.set_aspect("equal")
        ax.tick_params(labelsize=7)
        ax.add_patch(Rectangle((0, 0), scene.width, scene.height, fill=False, linewidth=1.5))
        self.ax = ax
        self._discs(
            scene.storage_spots, 2 * scene.bucket_radius, facecolors="none", edgecolors="0.85", lw=0.5
        )
        self._discs(scene.word_stations, 2 * scene.station_radius, facecolors=WORD_STATION_COLOUR)
        self._discs(scene.letter_stations, 2 * scene.station_radius, facecolors=LETTER_STATION_COLOUR)
        self.scene = scene
        self.fill_colours = ScalarMappable(Normalize(0.0, 1.0), FILL_COLOURS)
        self.buckets: EllipseCollection | None = None
        self.robots: EllipseCollection | None = None
        self.headings = LineCollection([], colors=ROBOT_COLOUR, linewidths=1.0, zorder=4)
        ax.add_collection(self.headings)
        bar_axes = self.figure.add_axes((0.25, 0.055, 0.5, 0.014))
        bar = self.figure.colorbar(self.fill_colours, cax=bar_axes, orientation="horizontal")
        bar.set_label("bucket fill (letters / capacity); red rim: carried", fontsize=7)
        bar.ax.tick_params(labelsize=6)
        self.title = ax.set_title("", fontsize=9)
        self._heading_length = 1.6 * scene.robot_radius

    def _discs(
        self, centres: np.ndarray, diameter: float, lw: float = 0.8, **style: object
    ) -> EllipseCollection:
        n = len(centres)
        discs = EllipseCollection(
            np.full(n, diameter),
            np.full(n, diameter),
            np.zeros(n),
            units="xy",
            offsets=centres,
            offset_transform=self.ax.transData,
            linewidths=lw,
            **style,
        )
        self.ax.add_collection(discs)
        return discs

    def show(self, frame: Frame) -> None:
        """Move the changing artists to ``frame``."""
        scene = self.scene
        buckets = self.buckets = self._sized(self.buckets, len(frame.bucket_xy), 2 * scene.bucket_radius)
        buckets.set_offsets(frame.bucket_xy)
        buckets.set_facecolor(self.fill_colours.to_rgba(frame.bucket_fill))
        carried = frame.bucket_carried
        buckets.set_edgecolor(np.where(carried[:, None], to_rgba_array(CARRIED_EDGE), to_rgba_array("0.4")))
        buckets.set_linewidth(np.where(carried, 2.0, 0.6))
        robot_diameter = 2 * ROBOT_DRAWN_RADIUS * scene.robot_radius
        robots = self.robots = self._sized(self.robots, len(frame.robot_xy), robot_diameter)
        robots.set_offsets(frame.robot_xy)
        robots.set_facecolor(ROBOT_COLOUR)
        heading = frame.robot_heading_rad
        tips = frame.robot_xy + self._heading_length * np.column_stack((np.cos(heading), np.sin(heading)))
        self.headings.set_segments(np.stack((frame.robot_xy, tips), axis=1))
        self.title.set_text(
            f"t = {frame.time_s:.1f} s   letters placed: {frame.letters_placed}   "
            f"words: {frame.words_completed}"
        )

    def _sized(self, discs: EllipseCollection | None, n: int, diameter: float) -> EllipseCollection:
        """``discs`` if it has ``n`` discs, else a new collection of ``n`` (sizes are fixed at creation)."""
        if discs is not None and len(discs.get_offsets()) == n:
            return discs
        if discs is not None:
            discs.remove()
        fresh = self._discs(np.zeros((n, 2)), diameter)
        fresh.set_zorder(3 if diameter < 2 * self.scene.bucket_radius else 2)
        return fresh


def render_png(sim: Simulation, path: str | os.PathLike[str], size_px: tuple[int, int] = SIZE_PX) -> None:
    """Draw the current state of ``sim`` (usually the final one) to a PNG of ``size_px`` pixels."""
    render_frame_png(snapshot(sim), path, size_px)


def render_frame_png(frame: Frame, path: str | os.PathLike[str], size_px: tuple[int, int] = SIZE_PX) -> None:
    """Draw one recorded frame to a PNG of ``size_px`` (width, height) pixels."""
    picture = _Picture(frame.scene, size_px)
    picture.show(frame)
    picture.figure.savefig(path, dpi=DPI)


def render_frame_rgb(frame: Frame, size_px: tuple[int, int] = SIZE_PX) -> np.ndarray:
    """One recorded frame as a (height, width, 3) uint8 RGB array: Gymnasium's ``rgb_array`` render."""
    picture = _Picture(frame.scene, size_px)
    picture.show(frame)
    canvas = picture.figure.canvas
    canvas.draw()
    return np.asarray(canvas.buffer_rgba())[..., :3].copy()  # type: ignore[attr-defined]


def render_gif(
    frames: Sequence[Frame],
    path: str | os.PathLike[str],
    fps: float = 10.0,
    size_px: tuple[int, int] = SIZE_PX,
) -> None:
    """Write recorded frames (e.g. ``FrameRecorder.frames``) as an animated GIF, one GIF frame each.

    Raises:
        ValueError: ``frames`` is empty.
    """
    if not frames:
        raise ValueError("frames is empty: record some with FrameRecorder before writing a GIF")
    picture = _Picture(frames[0].scene, size_px)
    writer = PillowWriter(fps=fps)
    with writer.saving(picture.figure, str(path), dpi=DPI):
        for frame in frames:
            picture.show(frame)
            writer.grab_frame()
