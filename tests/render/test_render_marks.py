"""What the pictures mark: each robot's current action, conflicts being resolved, collisions, the clock."""

from __future__ import annotations

import dataclasses

import matplotlib.image
import numpy as np
import pytest
from matplotlib.colors import to_rgb
from PIL import Image

from ei_framework.cli.run_config import configured_action_set
from ei_framework.render import FrameRecorder, render_frame_png, render_gif
from ei_framework.render.drawing import RESOLVING_COLOUR, action_colour
from ei_framework.sim.motion import MotionConfig
from ei_framework.sim.run_spec import PluginChoice, RunSpec
from ei_framework.sim.simulation import Simulation
from ei_framework.world.config import WorldConfig


def _simulation(learner: str = "fixed", kernel_learner: bool = True, duration_s: float = 30.0) -> Simulation:
    learning = learner != "fixed"
    return Simulation(
        RunSpec(
            world=WorldConfig(),
            motion=MotionConfig(),
            allocator=PluginChoice("simple", None),
            method=PluginChoice("original", None),
            learner=PluginChoice(learner, None),
            actions=configured_action_set("paper_base") if learning else (),
            actions_name="paper_base" if learning else "none",
            robots=12,
            seed=1,
            duration_s=duration_s,
            window_s=duration_s / 2,
            use_kernel_learner=kernel_learner,
        ),
        trace_decisions=True,  # the checks below compare frames with every decision
    )


class Checked(FrameRecorder):
    """A recorder that also checks each frame against the kernel's own state at the same moment."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.checked = 0

    def __call__(self, sim):
        before = len(self.frames)
        super().__call__(sim)
        if len(self.frames) == before:
            return
        frame = self.frames[-1]
        # A robot resolves a conflict from its conflict until its manoeuvre resumes the task (a conflict in
        # the step that resumed the previous manoeuvre ties the two times).
        conflict, resume = np.asarray(sim.fleet.last_conflict_time), np.asarray(sim.fleet.last_resume_time)
        assert np.all(conflict[frame.robot_resolving] >= resume[frame.robot_resolving])
        assert np.all(frame.robot_resolving[conflict > resume])
        # The Python learner's choices are the decisions the coordinator logged, robot by robot.
        coordinator = sim.coordinator
        if not coordinator.kernel_learner and coordinator.reflex_action is None:
            latest = {
                r: a for r, a in zip(coordinator.decision_robots, coordinator.decision_actions, strict=True)
            }
            assert frame.robot_action.tolist() == [latest.get(r, -1) for r in range(len(frame.robot_xy))]
        self.checked += 1


@pytest.fixture(scope="module")
def learned():
    sim = _simulation("stateless_q", kernel_learner=False)
    recorder = Checked(interval_s=0.25, max_frames=120)
    sim.run(observer=recorder)
    return sim, recorder


def test_frames_carry_the_python_learners_choices_and_the_conflicts(learned):
    _, recorder = learned
    assert recorder.checked == len(recorder.frames) > 100  # 30 s at 0.25 s, less the jumps between events
    frames = recorder.frames
    assert frames[0].scene.choice_rule == "latest"
    assert frames[0].scene.action_labels[2] == "repel(20ms)"
    assert any(f.robot_resolving.any() for f in frames)
    assert len({int(a) for f in frames for a in f.robot_action} - {-1}) >= 3  # several actions in use


def test_a_robot_marked_frozen_has_just_collided(learned):
    _, recorder = learned
    frames = recorder.frames
    marked = 0
    for k, frame in enumerate(frames):
        # The freeze lasts collision_penalty_time (0.5 s): 3 frames (0.75 s) back it had fewer collisions.
        if k >= 3 and frame.robot_frozen.any():
            earlier = frames[k - 3]
            assert frame.time_s - earlier.time_s >= WorldConfig().collision_penalty_time
            assert np.all(
                frame.robot_collisions[frame.robot_frozen] > earlier.robot_collisions[frame.robot_frozen]
            )
            marked += 1
    assert marked > 0


def test_a_fixed_method_colours_every_robot_with_its_action():
    sim = _simulation()
    recorder = FrameRecorder(interval_s=5.0, max_frames=4)
    sim.run(observer=recorder)
    assert all(np.all(f.robot_action == 0) for f in recorder.frames)
    assert recorder.frames[0].scene.action_labels == ("original",)


class KernelChoices(FrameRecorder):
    """Keeps, beside each frame, the kernel learner's greedy action of every robot read at that moment."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.greedy = []

    def __call__(self, sim):
        before = len(self.frames)
        super().__call__(sim)
        if len(self.frames) > before:
            conflicted = np.isfinite(np.asarray(sim.fleet.last_conflict_time))
            n = sim.fleet.robot_count
            self.greedy.append([sim.fleet.learner_greedy(r, 0) if conflicted[r] else -1 for r in range(n)])


def test_the_kernel_learners_robots_show_its_greedy_choice_and_reading_it_changes_nothing():
    plain = _simulation("stateless_q", kernel_learner=True, duration_s=20.0).run()
    sim = _simulation("stateless_q", kernel_learner=True, duration_s=20.0)
    recorder = KernelChoices(interval_s=1.0, max_frames=30)
    watched = sim.run(observer=recorder)
    assert sim.coordinator.kernel_learner
    assert recorder.frames[0].scene.choice_rule == "greedy"
    assert [f.robot_action.tolist() for f in recorder.frames] == recorder.greedy
    assert any(a >= 0 for row in recorder.greedy for a in row)
    same = lambda r: {k: v for k, v in r.items() if k != "wall_seconds"}  # noqa: E731
    assert same(watched) == same(plain)  # drawing reads the tables, it does not touch the run


def _share_near(pixels: np.ndarray, colour, tolerance: float = 0.08) -> float:
    return float(np.mean(np.all(np.abs(pixels[..., :3] - np.array(to_rgb(colour))) < tolerance, axis=-1)))


def test_robot_colour_and_conflict_ring_appear_where_the_frame_says(tmp_path, learned):
    _, recorder = learned
    frame = recorder.frames[-1]
    n = len(frame.robot_xy)
    paths = {}
    for name, action, resolving in (("none", -1, False), ("repel", 2, False), ("ring", -1, True)):
        varied = dataclasses.replace(
            frame, robot_action=np.full(n, action, dtype=np.int16), robot_resolving=np.full(n, resolving)
        )
        paths[name] = tmp_path / f"{name}.png"
        render_frame_png(varied, paths[name])
    pixels = {name: matplotlib.image.imread(path) for name, path in paths.items()}
    # By hand: the map (300 units high) spans 0.69 of 720 px, 1.66 px per unit; a robot is drawn at 0.8 of
    # its 4-unit radius, 5.3 px, of which a 1-px white edge leaves about 55 px of fill; 12 robots, some
    # overlapping: at least half of 12 * 55 px of the 480 x 720 picture turn repel's colour.
    expected = 12 * 55 / (480 * 720)
    repel = action_colour(2)
    assert _share_near(pixels["repel"], repel) - _share_near(pixels["none"], repel) > expected / 2
    ring = RESOLVING_COLOUR  # a 1.8-pt ring of radius 1.6 robot radii: more pixels than the fill
    assert _share_near(pixels["ring"], ring) - _share_near(pixels["none"], ring) > expected / 2


def test_each_gif_frame_matches_the_full_drawing_of_its_frame(tmp_path, learned):
    # The GIF restores a kept background and draws only the moving artists: it must look like a full drawing.
    _, recorder = learned
    frames = recorder.frames[::30]
    render_gif(frames, tmp_path / "run.gif")
    with Image.open(tmp_path / "run.gif") as gif:
        assert gif.n_frames == len(frames)
        for k, frame in enumerate(frames):
            gif.seek(k)
            animated = np.asarray(gif.convert("RGB"), dtype=float) / 255
            render_frame_png(frame, tmp_path / "still.png")
            still = matplotlib.image.imread(tmp_path / "still.png")[..., :3]
            assert animated.shape == still.shape
            differs = np.mean(np.any(np.abs(animated - still) > 0.15, axis=-1))
            assert differs < 0.01, f"frame {k}: {differs:.3%} of the pixels differ"


def test_the_clock_counts_to_the_runs_duration(learned):
    from ei_framework.render.drawing import SIZE_PX, _Picture

    _, recorder = learned
    frame = recorder.frames[-1]
    picture = _Picture(frame.scene, SIZE_PX)
    picture.show(frame)
    collisions = int(frame.robot_collisions.sum())
    assert picture.clock.get_text() == (
        f"t = {frame.time_s:6.1f} / 30 s   letters placed: {frame.letters_placed}   "
        f"words: {frame.words_completed}   collisions: {collisions}"
    )
