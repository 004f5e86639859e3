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
    """Base of every allocator; subclasses declare ``Params`` and register with ``@register_allocator``."""

    Params: ClassVar[type]
    plugin_name: ClassVar[str]

    def __init__(self, params: Any, view: AllocatorView, rng: np.random.Generator) -> None:
        self.params = params
        self.view = view
        self.rng = rng

    @abc.abstractmethod
    def next_task(self, robot: int) -> Task:
        """The task robot ``robot`` does next; it is idle, at rest, and may be carrying a bucket."""
