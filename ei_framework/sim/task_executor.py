"""Runs each robot's task as a queue of steps, one kernel command per step, advanced by kernel events.

This is the reference's BucketbotExample state queue (alphabet-soup reference, section 6), driven by
events instead of being polled every step: ARRIVED and COMMAND_DONE end a step, a station transfer ends a
parked robot's wait, and an empty queue asks the allocator for the next task.

:class:`GreedyTaskExecutor` runs the greedy world's tasks (``docs/greedy-world.md`` section 7) on the same
loop: its trips route along the waypoint graph, and its allocator keeps the books at the robots' events.
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Callable
from typing import ClassVar

import numpy as np
import numpy.typing as npt

from ei_framework import _kernel
from ei_framework.api.allocation import TaskAllocator
from ei_framework.api.tasks import DeliverLetter, FetchBundle, Roam, StoreBucket, Task
from ei_framework.sim.greedy_state import GreedyState
from ei_framework.sim.steps import (
    BundleTransferStep,
    MoveStep,
    PickupStep,
    RouteStep,
    SetdownStep,
    Step,
    WordTransferStep,
)
from ei_framework.sim.time_shares import TimeShares
from ei_framework.sim.warehouse_state import WarehouseState
from ei_framework.world.stations import Station

Point = tuple[float, float]
"""A map position (x, y), map units."""

_KERNEL_ENDED_STEPS = (PickupStep, SetdownStep, MoveStep, RouteStep)
"""Steps whose kernel command's end ends them (a tuple: ``A | B`` would build a union at every event)."""


class TaskExecutor:
    """Owns every robot's current task and remaining steps."""

    aborts_empty_transfers: ClassVar[bool] = False
    """Whether a transfer step that finds the robot without a bucket aborts the task (the greedy driver's
    rule); the simple world's tasks never get there without one."""

    def __init__(
        self,
        state: WarehouseState,
        next_task: Callable[[int], Task],
        on_station_request: Callable[[Station], None],
        shares: TimeShares,
    ) -> None:
        self.state = state
        self.fleet = state.fleet
        self.config = state.config
        self._next_task = next_task
        self._on_station_request = on_station_request
        self.shares = shares
        n = self.fleet.robot_count
        # The state's list, so that what the views report as a robot's task is what runs.
        self.tasks = state.tasks
        self.steps: list[deque[Step]] = [deque() for _ in range(n)]
        self.current: list[Step | None] = [None] * n
        self.pickups_aborted = 0
        # Called with the robot after each change of ``tasks[robot]`` (a kernel learner's task feature).
        self.on_task_change: Callable[[int], None] | None = None
        # Offset of the approach and exit points from a station centre: station radius + robot radius.
        self._approach = self.config.station_radius + self.config.robot_radius
        # Each station's (approach, centre, exit) points as Python floats, built once rather than from numpy
        # scalars at every task start.
        self._word_trips = [self._trip_points(xy) for xy in state.word_station_xy]
        self._letter_trips = [self._trip_points(xy) for xy in state.letter_station_xy]

    def start(self, now: float) -> None:
        """Give every robot its first task."""
        for robot in range(self.fleet.robot_count):
            self._begin_next_task(robot, now)

    # ---- events
    def step_finished(self, robot: int, now: float) -> None:
        """The current step's kernel command ended (ARRIVED or COMMAND_DONE)."""
        step = self.current[robot]
        if isinstance(step, _KERNEL_ENDED_STEPS) or step is None:
            self._advance(robot, now)
        # Transfer steps end with the station, not with the kernel's (infinite) hold.

    def transfer_finished(self, robot: int, now: float) -> None:
        """A station finished serving this robot: it may leave."""
        self._advance(robot, now)

    # ---- internals
    def _advance(self, robot: int, now: float) -> None:
        if not self.steps[robot]:
            self._finish_task(robot, now)
            self._begin_next_task(robot, now)
            return
        self._start_step(robot, self.steps[robot].popleft(), now)

    def _begin_next_task(self, robot: int, now: float) -> None:
        task = self._next_task(robot)
        self.tasks[robot] = task
        if self.on_task_change is not None:
            self.on_task_change(robot)
        self.steps[robot] = deque(self._expand(robot, task))
        self.shares.task_started(robot, task.kind, now)
        self._advance(robot, now)

    def _abort_task(self, robot: int, now: float) -> None:
        task = self.tasks[robot]
        if not isinstance(task, DeliverLetter | FetchBundle):
            raise RuntimeError(f"robot {robot} failed a pickup outside a station task ({task!r})")
        self.pickups_aborted += 1
        self.state.abandon(task)
        self.tasks[robot] = None
        self.steps[robot].clear()
        self._begin_next_task(robot, now)

    def _picked_up(self, robot: int, bucket: int) -> None:
        """A pickup succeeded (the simple world keeps the bucket's spot until its station task ends)."""

    def _set_down(self, robot: int, bucket: int, spot: int) -> None:
        """The carried bucket now stands on its reserved spot."""
        self.state.warehouse.storage.store(bucket, spot)  # type: ignore[union-attr]  # the simple books

    def _finish_task(self, robot: int, now: float) -> None:
        task = self.tasks[robot]
        storage = self.state.warehouse.storage
        if isinstance(task, DeliverLetter | FetchBundle):
            # The reference frees a bucket's spot only once its station task is done.
            storage.release(task.bucket)
        elif isinstance(task, StoreBucket):
            self.state.release_bucket(task.bucket)
        self.tasks[robot] = None
        if self.on_task_change is not None:
            self.on_task_change(robot)

    def _trip_points(self, xy: npt.NDArray[np.float64]) -> tuple[Point, Point, Point]:
        """A station's approach point (+y side), centre and exit point (-y side), map units."""
        sx, sy = float(xy[0]), float(xy[1])
        return (sx, sy + self._approach), (sx, sy), (sx, sy - self._approach)

    def _expand(self, robot: int, task: Task) -> list[Step]:
        if isinstance(task, Roam):
            return [MoveStep(task.x, task.y)]
        if isinstance(task, StoreBucket):
            x, y = self.state.warehouse.storage.position(task.spot).tolist()
            return [MoveStep(x, y), SetdownStep(task.spot)]
        steps: list[Step] = []
        if self.state.carried_bucket(robot) != task.bucket:
            bx, by = self.fleet.bucket_positions[task.bucket].tolist()
            steps += [MoveStep(bx, by), PickupStep(task.bucket)]
        if isinstance(task, DeliverLetter):
            approach, centre, leave = self._word_trips[task.request.station]
            transfer: Step = WordTransferStep(task.request.station, task.request.letter)
        else:
            approach, centre, leave = self._letter_trips[task.bundle.station]
            transfer = BundleTransferStep(task.bundle.station, task.bundle.letter)
        steps += [MoveStep(*approach), MoveStep(*centre), transfer, MoveStep(*leave)]
        return steps

    def _start_step(self, robot: int, step: Step, now: float) -> None:
        self.current[robot] = step
        self.shares.step_started(robot, step.kind, now)
        fleet = self.fleet
        if isinstance(step, MoveStep):
            fleet.move_to(robot, step.x, step.y)
        elif isinstance(step, RouteStep):
            fleet.route_to(robot, step.waypoint)
        elif isinstance(step, PickupStep):
            if fleet.pickup(robot, step.bucket, self.config.tolerance):
                self._picked_up(robot, step.bucket)
                fleet.hold(robot, self.config.bucket_pickup_setdown_time)
            else:
                # The reference aborts the task when the robot cannot snap onto the bucket (another robot
                # stands too close): its claims are undone and the robot asks for a new task.
                self._abort_task(robot, now)
        elif isinstance(step, SetdownStep):
            bucket = self.state.carried_bucket(robot)
            if not fleet.setdown(robot):
                raise RuntimeError(f"robot {robot} could not set bucket {bucket} down at rest")
            self._set_down(robot, bucket, step.spot)
            fleet.hold(robot, self.config.bucket_pickup_setdown_time)
        else:
            bucket = self.state.carried_bucket(robot)
            if bucket < 0 and self.aborts_empty_transfers:
                self._abort_task(robot, now)
                return
            stations = (
                self.state.warehouse.word_stations
                if isinstance(step, WordTransferStep)
                else self.state.warehouse.letter_stations
            )
            station = stations[step.station]
            # The station copies the position into floats at once, so the kernel view is safe to pass.
            station.request(robot, bucket, step.letter, fleet.bucket_positions[bucket], now)
            fleet.hold(robot, math.inf)
            self._on_station_request(station)


# Longer than the kernel's time slack (1e-9 s), far shorter than its minimum step (1/60 s).
_UNTIL_NEXT_EVALUATION_S = 1e-6


class GreedyTaskExecutor(TaskExecutor):
    """The greedy world's tasks (``docs/greedy-world.md`` section 7) and its allocator's bookkeeping.

    A station trip is [route to the bucket's spot waypoint, pickup, route to the station's centre
    waypoint, transfer] (the pickup legs only when the robot does not carry the bucket already), a store
    is [route to the spot waypoint, set down], a random small move a free ``move_to``. The allocator keeps
    the books of section 8.7 through its event hooks: ``bucket_picked_up`` after a pickup,
    ``bucket_set_down`` after a set-down, ``task_aborted`` for a failed pickup or a transfer without a
    bucket (then the robot stands for a step and asks for its next task at its next evaluation, as the
    reference's driver does).
    """

    aborts_empty_transfers = True

    def __init__(
        self,
        state: GreedyState,
        allocator: TaskAllocator,
        on_station_request: Callable[[Station], None],
        shares: TimeShares,
    ) -> None:
        super().__init__(state, allocator.next_task, on_station_request, shares)
        self.greedy = state
        self.allocator = allocator

    def _expand(self, robot: int, task: Task) -> list[Step]:
        state = self.greedy
        if isinstance(task, Roam):
            return [MoveStep(task.x, task.y)]
        if isinstance(task, StoreBucket):
            return [RouteStep(state.spot_waypoint(task.spot)), SetdownStep(task.spot)]
        steps: list[Step] = []
        if state.carried_bucket(robot) != task.bucket:
            steps += [RouteStep(state.bucket_waypoint(task.bucket)), PickupStep(task.bucket)]
        if isinstance(task, DeliverLetter):
            centre = state.word_station_waypoint(task.request.station)
            transfer: Step = WordTransferStep(task.request.station, task.request.letter)
        else:
            centre = state.letter_station_waypoint(task.bundle.station)
            transfer = BundleTransferStep(task.bundle.station, task.bundle.letter)
        return [*steps, RouteStep(centre), transfer]

    def _finish_task(self, robot: int, now: float) -> None:
        # The allocator freed the spot at the pickup and idled the bucket at its set-down.
        self.tasks[robot] = None
        if self.on_task_change is not None:
            self.on_task_change(robot)

    def _abort_task(self, robot: int, now: float) -> None:
        task = self.tasks[robot]
        if task is None:
            raise RuntimeError(f"robot {robot} aborted no task")
        self.pickups_aborted += isinstance(self.current[robot], PickupStep)
        self.allocator.task_aborted(robot, task)
        self.tasks[robot] = None
        self.steps[robot].clear()
        # The reference's driver only clears its queue here and asks for a task at the robot's next
        # evaluation, a step later (section 7). Asking at once would retry the same pickup against the same
        # blocker many times in one instant, losing a request or bundle at each try. A hold of zero would
        # end at once (the kernel re-runs an answered robot's command); one just past the kernel's time
        # slack ends the robot's turn and finishes at its next evaluation (a step of the minimum length).
        self.current[robot] = None
        self.fleet.hold(robot, _UNTIL_NEXT_EVALUATION_S)

    def _picked_up(self, robot: int, bucket: int) -> None:
        self.allocator.bucket_picked_up(robot, bucket)

    def _set_down(self, robot: int, bucket: int, spot: int) -> None:
        self.greedy.storage.set_down(bucket, spot)
        self.allocator.bucket_set_down(robot, bucket, spot)


def kernel_event_ends_step(kind: int) -> bool:
    """Which kernel events finish a task step (the rest are coordination or bookkeeping)."""
    return kind in (_kernel.ARRIVED, _kernel.COMMAND_DONE)
