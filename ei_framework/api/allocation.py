"""The task-allocator plugin interface: which job an idle robot takes next.

The warehouse asks the allocator whenever a robot's task queue runs empty; the allocator answers with a
:class:`~ei_framework.api.tasks.Task`. It sees the warehouse through an
:class:`~ei_framework.api.view.AllocatorView`: it may read it freely but changes it only through the view's
claims, so that two robots never get the same bucket, request or bundle.
"""

from __future__ import annotations

import abc
from typing import Any, ClassVar

import numpy as np

from ei_framework.api.tasks import Task
from ei_framework.api.view import AllocatorView


class TaskAllocator(abc.ABC):
    """Base of every allocator; subclasses declare ``Params`` and register with ``@register_allocator``.

    Attributes:
        needs_waypoints: The allocator also reads a :class:`~ei_framework.api.view.WaypointView`, which
            only a world with a waypoint graph provides; a run refuses it on any other world before it
            starts.
    """

    Params: ClassVar[type]
    plugin_name: ClassVar[str]
    needs_waypoints: ClassVar[bool] = False

    def __init__(self, params: Any, view: AllocatorView, rng: np.random.Generator) -> None:
        self.params = params
        self.view = view
        self.rng = rng

    @abc.abstractmethod
    def next_task(self, robot: int) -> Task:
        """The task robot ``robot`` does next; it is idle, at rest, and may be carrying a bucket."""

    # ---- events, for allocators that keep the books themselves (the greedy reference's agents do:
    # docs/greedy-world.md 8.7). The simple world's core keeps its own books and never calls these.
    def bucket_picked_up(self, robot: int, bucket: int) -> None:
        """Robot ``robot`` has just picked ``bucket`` up (its task goes on)."""
        return None

    def bucket_set_down(self, robot: int, bucket: int, spot: int) -> None:
        """Robot ``robot`` has just set ``bucket`` down at storage spot ``spot``."""
        return None

    def task_aborted(self, robot: int, task: Task) -> None:
        """The robot's ``task`` was dropped unfinished (a failed pickup, or a transfer without a bucket).

        Called before the robot asks for its next task; the allocator gives back what the task claimed.
        """
        return None
