"""Pictures of a run: a top-down PNG of one moment and a GIF of recorded frames (headless, Agg).

Typical use::

    recorder = FrameRecorder.spread_over(spec.end_s, max_frames=120)
    sim.run(observer=recorder)
    render_png(sim, "final.png")
    render_gif(recorder.frames, "run.gif")
"""

from ei_framework.render.drawing import render_frame_png, render_frame_rgb, render_gif, render_png
from ei_framework.render.frames import Frame, FrameRecorder, Scene, snapshot

__all__ = [
    "Frame",
    "FrameRecorder",
    "Scene",
    "render_frame_png",
    "render_frame_rgb",
    "render_gif",
    "render_png",
    "snapshot",
]
