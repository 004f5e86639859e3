"""``task``: what the robot is doing for the warehouse (deliver, replenish, store, roam)."""

from __future__ import annotations

from dataclasses import dataclass

from ei_framework.api import KernelTask, StateFeature, StateView, TaskKind, register_state_feature

_KINDS = list(TaskKind)


@register_state_feature("task")
class Task(StateFeature):
    """The kind of the robot's current task ("taking a bucket to be processed", "back to storage", ...)."""

    @dataclass(frozen=True)
    class Params:
        """The task feature has no parameters."""

    @property
    def size(self) -> int:
        """Number of task kinds."""
        return len(_KINDS)

    def observe(self, robot: int, view: StateView) -> int:
        """Index of the current task's kind (roam while between tasks)."""
        task = view.task_of(robot)
        return _KINDS.index(task.kind) if task is not None else _KINDS.index(TaskKind.ROAM)

    def kernel_feature(self) -> KernelTask:
        """The value changes only with the task, so the core can push it to the kernel at each change."""
        return KernelTask(self.size)
