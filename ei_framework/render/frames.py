"""Snapshots of a run for drawing: the fixed scene once, and small per-moment frames that point to it.

A frame copies only what moves or changes (robot and bucket positions, headings, fill levels, carried
flags, counters), so that recording a hundred frames of a 600-s run costs a few hundred kilobytes and no
noticeable time; the map, stations and storage spots live in one shared :class:`Scene`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt

from ei_framework import _kernel

if TYPE_CHECKING:
    from ei_framework.sim.simulation import Simulation

FloatArray = npt.NDArray[np.float64]


@dataclass(frozen=True)
class Scene:
    """What does not change during a run; map units throughout.

    Attributes:
        width: Map extent along x.
        height: Map extent along y.
        word_stations: Word station centres, shape (n, 2).
        letter_stations: Letter station centres, shape (n, 2).
        storage_spots: Centres of the registered storage spots, shape (n, 2).
        station_radius: Station disc radius.
        robot_radius: Robot disc radius.
        bucket_radius: Bucket disc radius.
        bucket_capacity: Letters a bucket holds at most (the fill fraction's denominator).
        duration_s: Simulated seconds of the whole run (the clock's end).
        action_labels: The action set's labels (``repel(20ms)``), indexed by ``Frame.robot_action``.
        choice_rule: What ``Frame.robot_action`` is: ``latest``, the action chosen at the robot's latest
            conflict; or ``greedy``, its learner's greedy choice now. The kernel-resident learner decides
            inside the kernel and hands its choices over in bulk, so for it the frames show the greedy
            choice read from its tables (what it picks unless it explores).
    """

    width: float
    height: float
    word_stations: FloatArray
    letter_stations: FloatArray
    storage_spots: FloatArray
    station_radius: float
    robot_radius: float
    bucket_radius: float
    bucket_capacity: int
    duration_s: float = math.nan
    action_labels: tuple[str, ...] = ()
    choice_rule: str = "latest"

    @classmethod
    def of(cls, sim: Simulation) -> Scene:
        """The scene of a simulation."""
        config = sim.warehouse.config
        storage = sim.warehouse.storage
        return cls(
            width=config.map_width,
            height=config.map_height,
            word_stations=sim.state.word_station_xy.copy(),
            letter_stations=sim.state.letter_station_xy.copy(),
            # Spots are 0 .. n_spots - 1 in both worlds' books (grid cells, or the greedy layout's spots).
            storage_spots=np.array([storage.position(s) for s in range(storage.n_spots)]).reshape(-1, 2),
            station_radius=config.station_radius,
            robot_radius=config.robot_radius,
            bucket_radius=config.bucket_radius,
            bucket_capacity=config.bucket_capacity,
            duration_s=sim.spec.end_s,
            action_labels=tuple(action.describe() for action in sim.coordinator.actions),
            choice_rule="greedy" if sim.coordinator.kernel_learner else "latest",
        )


@dataclass(frozen=True)
class Frame:
    """The moving part of the warehouse at one moment.

    Attributes:
        scene: The shared fixed part.
        time_s: Simulated time of the snapshot.
        robot_xy: Robot centres, shape (N, 2).
        robot_heading_rad: Robot headings, shape (N,).
        bucket_xy: Bucket centres, shape (M, 2).
        bucket_fill: Letters over capacity per bucket, in [0, 1], shape (M,).
        bucket_carried: Whether a robot carries the bucket, shape (M,).
        letters_placed: Letters moved into words so far (the paper's measure).
        words_completed: Words finished so far.
        robot_action: Per robot, the index of its action (see ``Scene.choice_rule``; -1 before the robot's
            first conflict), shape (N,).
        robot_resolving: Whether the robot is in a coordination manoeuvre now, shape (N,).
        robot_frozen: Whether the robot is frozen after a collision now, shape (N,).
        robot_collisions: Collisions of each robot so far (with robots, buckets and walls), shape (N,).
    """

    scene: Scene
    time_s: float
    robot_xy: FloatArray
    robot_heading_rad: FloatArray
    bucket_xy: FloatArray
    bucket_fill: FloatArray
    bucket_carried: npt.NDArray[np.bool_]
    letters_placed: int
    words_completed: int
    robot_action: npt.NDArray[np.int16] = field(default_factory=lambda: np.zeros(0, dtype=np.int16))
    robot_resolving: npt.NDArray[np.bool_] = field(default_factory=lambda: np.zeros(0, dtype=bool))
    robot_frozen: npt.NDArray[np.bool_] = field(default_factory=lambda: np.zeros(0, dtype=bool))
    robot_collisions: npt.NDArray[np.int64] = field(default_factory=lambda: np.zeros(0, dtype=np.int64))


def _current_actions(sim: Simulation) -> npt.NDArray[np.int16]:
    """Each robot's action: the constant one, the Python learner's latest, or the kernel learner's greedy.

    Reading the kernel learner's tables changes nothing in the run; -1 marks robots without a conflict yet.
    """
    coordinator = sim.coordinator
    n = sim.fleet.robot_count
    if coordinator.reflex_action is not None:
        return np.full(n, coordinator.reflex_action, dtype=np.int16)
    if not coordinator.kernel_learner:
        return np.array(coordinator.previous_action, dtype=np.int16)
    uses_state = coordinator.learner.uses_state
    conflicted = np.isfinite(np.asarray(sim.fleet.last_conflict_time))
    return np.array(
        [
            coordinator.greedy_action(r, coordinator.state_of(r) if uses_state else 0)
            if conflicted[r]
            else -1
            for r in range(n)
        ],
        dtype=np.int16,
    )


def snapshot(sim: Simulation, scene: Scene | None = None) -> Frame:
    """Copy the moving state of ``sim`` now; pass ``scene`` to share one across frames."""
    fleet = sim.fleet
    inventory = sim.warehouse.inventory
    loads = np.asarray(inventory.counts).sum(axis=1)
    now = float(fleet.time)
    return Frame(
        scene=Scene.of(sim) if scene is None else scene,
        time_s=now,
        robot_xy=np.array(fleet.positions, dtype=np.float64),
        robot_heading_rad=np.array(fleet.headings, dtype=np.float64),
        bucket_xy=np.array(fleet.bucket_positions, dtype=np.float64),
        bucket_fill=loads / inventory.capacity,
        bucket_carried=np.asarray(fleet.bucket_carriers) >= 0,
        letters_placed=sim.warehouse.letters_placed,
        words_completed=sim.warehouse.words_completed,
        robot_action=_current_actions(sim),
        robot_resolving=np.asarray(fleet.manoeuvre_kinds) != _kernel.MANOEUVRE_NONE,
        robot_frozen=np.asarray(fleet.frozen_until) > now,
        robot_collisions=np.asarray(fleet.collisions).sum(axis=1).astype(np.int64),
    )


class FrameRecorder:
    """A ``Simulation.run`` observer that keeps one frame every ``interval_s`` simulated seconds.

    The observer runs after every event and wake-up, so a frame is taken at the first one at or after each
    frame time: spacing is ``interval_s`` to within the gap between events (a fraction of a second with a
    busy fleet). If the run jumps past several frame times at once, one frame stands for them all, so the
    frames always show distinct moments. Recording stops after ``max_frames`` frames, which bounds both
    memory and the time to write an animation. The first event comes a second or so into a run; call the
    recorder once before ``run`` to have a frame of the start positions.

    Args:
        interval_s: Simulated seconds between frames, > 0.
        max_frames: Frames kept at most, >= 1.
        start_s: Simulated time of the first frame.
    """

    def __init__(self, interval_s: float = 0.5, max_frames: int = 120, start_s: float = 0.0) -> None:
        if not (math.isfinite(interval_s) and interval_s > 0):
            raise ValueError(f"interval_s={interval_s} is invalid: must be a finite time > 0 s")
        if max_frames < 1:
            raise ValueError(f"max_frames={max_frames} is invalid: must be >= 1")
        self.interval_s = interval_s
        self.max_frames = max_frames
        self.frames: list[Frame] = []
        self._next_s = start_s
        self._scene: Scene | None = None

    @classmethod
    def spread_over(cls, duration_s: float, max_frames: int = 120) -> FrameRecorder:
        """A recorder whose ``max_frames`` frames cover a whole run of ``duration_s`` seconds."""
        return cls(interval_s=duration_s / max_frames, max_frames=max_frames)

    @property
    def full(self) -> bool:
        """Whether the frame budget is used up."""
        return len(self.frames) >= self.max_frames

    def __call__(self, sim: Simulation) -> None:
        """Take a frame if the next frame time has come (the observer hook)."""
        now = sim.fleet.time
        if now < self._next_s or self.full:
            return
        if self._scene is None:
            self._scene = Scene.of(sim)
        self.frames.append(snapshot(sim, self._scene))
        # The next frame time after now, on the grid start_s + k * interval_s.
        self._next_s += self.interval_s * (math.floor((now - self._next_s) / self.interval_s) + 1)
