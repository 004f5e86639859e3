"""Everything one simulation run needs, validated, as plain data (so it can cross a process pool)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from ei_framework.sim.motion import MotionConfig
from ei_framework.world.config import WorldConfig


@dataclass(frozen=True)
class PluginChoice:
    """A plugin selected by registry name, with its (validated) parameters."""

    name: str
    params: Any


@dataclass(frozen=True)
class RunSpec:
    """One replication: world, motion, plugins and run length.

    Attributes:
        robots: Fleet size.
        seed: Seeds every random stream of the run (world, placement, kernel, plugins).
        duration_s: Simulated seconds that are measured.
        window_s: The last ``window_s`` seconds are the measurement window.
        warmup_s: Simulated seconds before the measured ``duration_s``. At their end every statistic starts
            again from zero, as the reference's statistics reset does after its warm-up; the robots, the
            stock and the learners carry on. 0 measures from the start.
        dt_s: A fixed kernel step in seconds, or None for the reference's time advance (each step runs to
            the earliest robot or station event, clamped to [1/60, 0.144] s for the default world).
        use_reflexes: Let the kernel apply fixed methods' answers itself (a speed-up; results are equal).
            False sends every conflict to Python, learning included.
        use_kernel_learner: Let the kernel run a learner that has a kernel backend (stateless_q,
            multistate_q and random over reflex actions) instead of Python. Same rules and the same draws:
            those learners draw from a ``_kernel.Random`` of the kernel learner's seed on the Python path
            too, so the results are identical and only the speed differs.
        learner, reward, actions, state: What robots learn with; an empty ``actions`` means ``(method,)``.
    """

    world: WorldConfig
    motion: MotionConfig
    allocator: PluginChoice
    method: PluginChoice
    learner: PluginChoice = PluginChoice("fixed", None)
    reward: PluginChoice = PluginChoice("ei", None)
    actions: tuple[PluginChoice, ...] = ()  # empty: the single action is `method`
    actions_name: str = "none"
    state: tuple[PluginChoice, ...] = ()
    robots: int = 20
    seed: int = 0
    duration_s: float = 600.0
    window_s: float = 300.0
    warmup_s: float = 0.0
    dt_s: float | None = None
    use_reflexes: bool = True
    use_kernel_learner: bool = True
    record: dict[str, Any] = field(default_factory=dict)  # the resolved config, echoed into results

    @property
    def end_s(self) -> float:
        """When the run ends on the simulation clock: the warm-up, then the measured duration."""
        return self.warmup_s + self.duration_s
