"""PNG stills and GIF clips: files appear, decode, have the requested size and frame count."""

from __future__ import annotations

import dataclasses

import matplotlib.image
import numpy as np
import pytest
from PIL import Image

from ei_framework.api import ALLOCATORS, METHODS, build_params
from ei_framework.cli.run_config import specs_from_config
from ei_framework.render import FrameRecorder, render_frame_png, render_gif, render_png, snapshot
from ei_framework.render.frames import Scene
from ei_framework.sim.motion import MotionConfig
from ei_framework.sim.run_spec import PluginChoice, RunSpec
from ei_framework.sim.simulation import Simulation
from ei_framework.world.config import WorldConfig
from tests.allocators.test_greedy_reference_config import composed


def simulation(duration_s: float, robots: int = 8) -> Simulation:
    spec = RunSpec(
        world=WorldConfig(),
        motion=MotionConfig(),
        allocator=PluginChoice("simple", build_params(ALLOCATORS.get("simple"), "allocator", {})),
        method=PluginChoice("original", build_params(METHODS.get("original"), "method", {})),
        robots=robots,
        seed=2,
        duration_s=duration_s,
        window_s=duration_s / 2,
    )
    return Simulation(spec)


@pytest.fixture(scope="module")
def recorded() -> tuple[Simulation, FrameRecorder]:
    sim = simulation(40.0)
    recorder = FrameRecorder(interval_s=1.0, max_frames=12)
    sim.run(observer=recorder)
    return sim, recorder


def test_png_of_the_final_state_decodes_with_the_requested_size(tmp_path, recorded):
    sim, _ = recorded
    path = tmp_path / "final.png"
    render_png(sim, path, size_px=(300, 450))
    pixels = matplotlib.image.imread(path)
    assert pixels.shape[:2] == (450, 300)  # rows are the height
    assert pixels.std() > 0.05  # something was drawn, not a blank canvas


def test_default_png_size_is_480_by_720(tmp_path, recorded):
    sim, _ = recorded
    path = tmp_path / "default.png"
    render_png(sim, path)
    assert matplotlib.image.imread(path).shape[:2] == (720, 480)


def test_png_shows_carried_buckets_in_the_carried_colour(tmp_path):
    # With and without a carried bucket the pictures differ exactly where the red rim is drawn.
    sim = simulation(0.0, robots=1)
    frame = snapshot(sim)
    carried = np.zeros_like(frame.bucket_carried)
    carried[0] = True
    plain_path, marked_path = tmp_path / "plain.png", tmp_path / "marked.png"
    render_frame_png(frame, plain_path)
    render_frame_png(dataclasses.replace(frame, bucket_carried=carried), marked_path)
    plain, marked = matplotlib.image.imread(plain_path), matplotlib.image.imread(marked_path)
    changed = np.any(np.abs(plain - marked) > 0.05, axis=2)
    assert 0 < changed.sum() < 0.01 * changed.size
    reddish = marked[changed][:, 0] - marked[changed][:, 2]
    assert (reddish > 0.3).mean() > 0.5


def test_recorder_keeps_one_frame_per_interval_up_to_its_budget(recorded):
    _, recorder = recorded
    times = np.array([frame.time_s for frame in recorder.frames])
    assert len(times) == 12
    assert np.all(np.diff(times) > 0)
    # Frame k is taken at the first event at or after k seconds, and before the next frame time.
    assert np.all(times >= np.arange(12))
    assert np.all(np.floor(times[1:]) > np.floor(times[:-1]))
    assert len({id(frame.scene) for frame in recorder.frames}) == 1  # the fixed scene is shared


def test_recorder_frames_are_copies_not_views_of_the_kernel(recorded):
    _, recorder = recorded
    first, last = recorder.frames[0], recorder.frames[-1]
    assert not np.allclose(first.robot_xy, last.robot_xy)


def test_gif_has_one_frame_per_recorded_frame(tmp_path, recorded):
    _, recorder = recorded
    path = tmp_path / "run.gif"
    render_gif(recorder.frames, path, size_px=(240, 360))
    with Image.open(path) as gif:
        assert gif.n_frames == 12
        assert gif.size == (240, 360)


def test_gif_of_no_frames_is_refused(tmp_path):
    with pytest.raises(ValueError, match="frames is empty"):
        render_gif([], tmp_path / "empty.gif")
    assert not (tmp_path / "empty.gif").exists()


@pytest.mark.parametrize(("interval_s", "max_frames"), [(0.0, 10), (float("nan"), 10), (1.0, 0)])
def test_recorder_rejects_bad_settings(interval_s, max_frames):
    with pytest.raises(ValueError):
        FrameRecorder(interval_s=interval_s, max_frames=max_frames)


def test_a_greedy_world_picture_shows_its_84_spots(tmp_path):
    (spec,) = specs_from_config(composed("world=greedy", "robots=4", "warmup=0", "duration=2", "window=2"))
    sim = Simulation(spec)
    sim.run()
    spots = Scene.of(sim).storage_spots
    # The storage nodes of the default grid: x = 27.5 + 13 j for j in 2-4 and 6-9, 12 rows.
    assert spots.shape == (84, 2)
    assert sorted(set(spots[:, 0].tolist())) == [27.5 + 13 * j for j in (2, 3, 4, 6, 7, 8, 9)]
    path = tmp_path / "greedy.png"
    render_png(sim, path)
    assert path.stat().st_size > 0
