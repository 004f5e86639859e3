"""The task-allocator plugin interface: which job an idle robot takes next.

The warehouse asks the allocator whenever a robot's task queue runs empty; the allocator answers with a
:class:`~ei_framework.world.tasks.Task`. It may read the warehouse freely but changes it only through the
reservation helpers the warehouse offers, so that two robots never get the same bucket or bundle.
"""

from __future__ import annotations

import abc
from typing import TYPE_CHECKING, Any, ClassVar

import numpy as np

if TYPE_CHECKING:
    from ei_framework.sim.tasks import Task
    from ei_framework.sim.warehouse_state import WarehouseState


class TaskAllocator(abc.ABC):
    """Base of every allocator; subclasses declare ``Params`` and register with ``@register_allocator``."""

    Params: ClassVar[type]
    plugin_name: ClassVar[str]

    def __init__(self, params: Any, warehouse: WarehouseState, rng: np.random.Generator) -> None:
        self.params = params
        self.warehouse = warehouse
        self.rng = rng

    @abc.abstractmethod
    def next_task(self, robot: int) -> Task:
        """The task robot ``robot`` does next; it is idle, at rest, and may be carrying a bucket."""
