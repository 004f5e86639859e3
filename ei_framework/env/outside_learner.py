"""The learner's seat in a run driven through ``ei_framework.env``: the environment's caller decides."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import ClassVar

from ei_framework.api.learning import Learner


class OutsideLearner(Learner):
    """Stands for the caller of the environment; never asked to choose or to learn.

    It is built like any learner, from the run's learner stream, so every other stream of the run is as in
    ``ei-run``, and :attr:`seed` is the seed a built-in learner of the same run would get. Having neither a
    constant action nor a kernel program, it makes every conflict stop the kernel and reach Python, where
    the environment hands it out. It is not registered: ``learner=env`` is not a configuration.
    """

    @dataclass(frozen=True)
    class Params:
        """No parameters."""

    plugin_name: ClassVar[str] = "env"
    #: The caller's greedy choice per robot, for the summary's ``final_greedy`` (set by the environment).
    greedy: Callable[[int], int] | None = None

    def choose(self, robot: int, state: int) -> int:
        """Never called: the environment's caller chooses."""
        raise RuntimeError("the environment's caller chooses every action; OutsideLearner.choose is unused")

    def update(self, robot: int, action: int, cost: float, state: int, next_state: int) -> None:
        """Never called: the caller learns from the environment's rewards."""
        raise RuntimeError("the environment's caller learns from rewards; OutsideLearner.update is unused")

    def greedy_action(self, robot: int, state: int) -> int:
        """The caller's greedy choice, as it gave it to ``summary(final_greedy=...)``."""
        if self.greedy is None:
            raise RuntimeError("no greedy choices were given to the environment's summary")
        return self.greedy(robot)
