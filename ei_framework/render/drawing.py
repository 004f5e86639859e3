"""Top-down pictures of the warehouse in the style of the paper's Figure 1, as PNG stills and GIF clips.

What a picture shows: stations, storage spots and buckets (shaded by fill, a red rim when carried), robots
coloured by the action they chose at their latest conflict (or the one fixed method; for the kernel
learner, its greedy choice now), a ring around each robot resolving a conflict, a cross on each robot
frozen after a collision (the world's ``collision_penalty_time``, 0.5 s by default), a clock, and a legend
of all of it.

Everything is drawn on a bare Agg canvas (no pyplot, no display, no global backend switch), so rendering
works on headless machines and inside test runs. A GIF draws the fixed scene once, keeps the pixels, and
per frame restores them and draws only the moving artists (blitting); Pillow then writes the frames with
one shared palette, so each frame after the first stores only the region that changed. A full redraw per
frame, and a palette per frame, cost most of a GIF's time and size.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.cm import ScalarMappable
from matplotlib.collections import EllipseCollection, LineCollection
from matplotlib.colors import Normalize, to_rgba, to_rgba_array
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Rectangle
from PIL import Image

from ei_framework.render.frames import Frame, Scene, snapshot

if TYPE_CHECKING:
    from ei_framework.sim.simulation import Simulation

SIZE_PX = (480, 720)
"""Default picture size, width x height pixels: the map's 2:3 aspect plus room for the clock and legend."""

DPI = 100
FILL_COLOURS = "YlGnBu"  # light = empty, dark = full; stays readable in grey print
CARRIED_EDGE = "crimson"
WORD_STATION_COLOUR = "tab:green"
LETTER_STATION_COLOUR = "tab:orange"
UNKNOWN_ACTION_COLOUR = "0.45"
RESOLVING_COLOUR = "magenta"
COLLIDED_COLOUR = "red"
# Actions avoid the stations' orange and green and the unknown grey.
ACTION_COLOURS = (
    "#1f77b4",
    "#d62728",
    "#9467bd",
    "#e377c2",
    "#17becf",
    "#8c564b",
    "#bcbd22",
    "#000000",
    "#ff9896",
    "#aec7e8",
)
ROBOT_DRAWN_RADIUS = 0.8
"""Robots are drawn at this fraction of their radius, so that the rim of a carried bucket stays visible."""
RING_RADIUS = 1.6
"""The conflict ring's radius, in robot radii."""


def action_colour(action: int) -> tuple[float, float, float, float]:
    """The colour of action ``action`` (-1: no choice yet, or not known)."""
    if action < 0:
        return to_rgba(UNKNOWN_ACTION_COLOUR)
    return to_rgba(ACTION_COLOURS[action % len(ACTION_COLOURS)])


class _Picture:
    """One figure of a scene, with the artists that frames update."""

    def __init__(self, scene: Scene, size_px: tuple[int, int], animated: bool = False) -> None:
        width_px, height_px = size_px
        self.figure = Figure(figsize=(width_px / DPI, height_px / DPI), dpi=DPI)
        self.canvas = FigureCanvasAgg(self.figure)
        ax = self.figure.add_axes((0.08, 0.25, 0.88, 0.69))
        ax.set_xlim(0, scene.width)
        ax.set_ylim(0, scene.height)
        ax.set_aspect("equal")
        ax.tick_params(labelsize=7)
        ax.add_patch(Rectangle((0, 0), scene.width, scene.height, fill=False, linewidth=1.5))
        self.ax = ax
        self.scene = scene
        self.animated = animated
        self._discs(
            scene.storage_spots, 2 * scene.bucket_radius, facecolors="none", edgecolors="0.85", lw=0.5
        )
        self._discs(scene.word_stations, 2 * scene.station_radius, facecolors=WORD_STATION_COLOUR)
        self._discs(scene.letter_stations, 2 * scene.station_radius, facecolors=LETTER_STATION_COLOUR)
        self.fill_colours = ScalarMappable(Normalize(0.0, 1.0), FILL_COLOURS)
        self.buckets: EllipseCollection | None = None
        self.robots: EllipseCollection | None = None
        self.rings: EllipseCollection | None = None
        self.headings = self._moving(LineCollection([], colors="black", linewidths=1.0, zorder=5))
        ax.add_collection(self.headings)
        (self.crosses,) = ax.plot([], [], "x", color=COLLIDED_COLOUR, markersize=7, mew=2.0, zorder=6)
        self._moving(self.crosses)
        bar_axes = self.figure.add_axes((0.3, 0.205, 0.4, 0.012))
        bar = self.figure.colorbar(self.fill_colours, cax=bar_axes, orientation="horizontal")
        bar.set_label("bucket fill (letters / capacity); red rim: carried", fontsize=7, labelpad=1)
        bar.ax.tick_params(labelsize=6, pad=1)
        self._legend(scene)
        self.clock = self._moving(self.figure.text(0.5, 0.965, "", ha="center", va="center", fontsize=10))
        self._heading_length = 1.3 * scene.robot_radius

    def _moving(self, artist: Any) -> Any:
        artist.set_animated(self.animated)
        return artist

    def _legend(self, scene: Scene) -> None:
        def disc(colour: Any, label: str, edge: Any = "none", size: float = 8) -> Line2D:
            return Line2D([], [], ls="", marker="o", ms=size, mfc=colour, mec=edge, mew=1.5, label=label)

        handles = [
            disc(WORD_STATION_COLOUR, "word station"),
            disc(LETTER_STATION_COLOUR, "letter station"),
            disc("none", "robot resolving a conflict", edge=RESOLVING_COLOUR, size=10),
            Line2D([], [], ls="", marker="x", color=COLLIDED_COLOUR, mew=2, label="robot just collided"),
        ]
        verb = "preferring" if scene.choice_rule == "greedy" else "using"
        labels = scene.action_labels or ("robot",)
        handles += [disc(action_colour(k), f"robot {verb} {label}") for k, label in enumerate(labels)]
        handles.append(disc(action_colour(-1), "robot: no conflict yet"))
        self.figure.legend(
            handles=handles,
            loc="lower center",
            bbox_to_anchor=(0.5, 0.0),
            ncol=2,
            fontsize=6.5,
            frameon=False,
            handletextpad=0.3,
            columnspacing=1.0,
            labelspacing=0.3,
        )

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
        buckets = self.buckets = self._sized(self.buckets, len(frame.bucket_xy), 2 * scene.bucket_radius, 2)
        buckets.set_offsets(frame.bucket_xy)
        buckets.set_facecolor(self.fill_colours.to_rgba(frame.bucket_fill))
        carried = frame.bucket_carried
        buckets.set_edgecolor(np.where(carried[:, None], to_rgba_array(CARRIED_EDGE), to_rgba_array("0.4")))
        buckets.set_linewidth(np.where(carried, 2.0, 0.6))

        n = len(frame.robot_xy)
        robot_diameter = 2 * ROBOT_DRAWN_RADIUS * scene.robot_radius
        robots = self.robots = self._sized(self.robots, n, robot_diameter, 4)
        robots.set_offsets(frame.robot_xy)
        actions = frame.robot_action if len(frame.robot_action) == n else np.full(n, -1)
        robots.set_facecolor([action_colour(int(a)) for a in actions])
        robots.set_edgecolor("white")
        robots.set_linewidth(0.8)

        resolving = frame.robot_resolving if len(frame.robot_resolving) == n else np.zeros(n, dtype=bool)
        ring_diameter = 2 * RING_RADIUS * scene.robot_radius
        rings = self.rings = self._sized(self.rings, n, ring_diameter, 3)
        rings.set_offsets(frame.robot_xy)
        rings.set_facecolor("none")
        rings.set_edgecolor(np.where(resolving[:, None], to_rgba_array(RESOLVING_COLOUR), 0.0))
        rings.set_linewidth(np.where(resolving, 1.8, 0.0))

        collided = frame.robot_frozen if len(frame.robot_frozen) == n else np.zeros(n, dtype=bool)
        self.crosses.set_data(frame.robot_xy[collided, 0], frame.robot_xy[collided, 1])
        heading = frame.robot_heading_rad
        tips = frame.robot_xy + self._heading_length * np.column_stack((np.cos(heading), np.sin(heading)))
        self.headings.set_segments(np.stack((frame.robot_xy, tips), axis=1))
        end = f" / {scene.duration_s:g} s" if np.isfinite(scene.duration_s) else " s"
        self.clock.set_text(
            f"t = {frame.time_s:6.1f}{end}   letters placed: {frame.letters_placed}   "
            f"words: {frame.words_completed}   collisions: {int(frame.robot_collisions.sum())}"
        )

    def _sized(
        self, discs: EllipseCollection | None, n: int, diameter: float, zorder: float
    ) -> EllipseCollection:
        """``discs`` if it has ``n`` discs, else a new collection of ``n`` (sizes are fixed at creation)."""
        if discs is not None and len(discs.get_offsets()) == n:
            return discs
        if discs is not None:
            discs.remove()
        fresh = self._moving(self._discs(np.zeros((n, 2)), diameter))
        fresh.set_zorder(zorder)
        return fresh

    def moving_artists(self) -> list[Any]:
        """The artists a frame changes, in drawing order."""
        found = [self.buckets, self.rings, self.robots, self.headings, self.crosses, self.clock]
        return sorted((a for a in found if a is not None), key=lambda a: a.get_zorder())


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
    return np.asarray(canvas.buffer_rgba())[..., :3].copy()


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
    picture = _Picture(frames[0].scene, size_px, animated=True)
    canvas = picture.canvas
    picture.show(frames[0])  # creates the moving collections before the background is kept
    canvas.draw()  # everything but the moving artists
    background = canvas.copy_from_bbox(picture.figure.bbox)
    rgb = []
    for frame in frames:
        picture.show(frame)
        canvas.restore_region(background)
        for artist in picture.moving_artists():
            picture.figure.draw_artist(artist)
        rgb.append(Image.frombuffer("RGBA", canvas.get_width_height(), canvas.buffer_rgba()).convert("RGB"))
    palette = _shared_palette([rgb[0], rgb[len(rgb) // 2], rgb[-1]])
    images = [image.quantize(palette=palette, dither=Image.Dither.NONE) for image in rgb]
    images[0].save(
        path,
        save_all=True,
        append_images=images[1:],
        duration=round(1000 / fps),
        loop=0,
        optimize=False,
    )


def _shared_palette(samples: list[Image.Image]) -> Image.Image:
    """One 256-colour palette for every frame, from a strip of sample frames (start, middle, end)."""
    width, height = samples[0].size
    strip = Image.new("RGB", (width, height * len(samples)))
    for k, sample in enumerate(samples):
        strip.paste(sample, (0, k * height))
    return strip.quantize(colors=256, method=Image.Quantize.MEDIANCUT, dither=Image.Dither.NONE)
