"""The single call point of every coordination decision.

A conflict (or blocked) event from the kernel reaches :meth:`FixedMethodCoordinator.on_conflict`, which
hands it to the robot's coordination method. When the method offers a kernel reflex, the kernel applies
it without calling Python at all; the decision point is still the method's (the reflex *is* its answer),
and the kernel still logs the event for the interval books.
"""

from __future__ import annotations

from ei_framework import _kernel
from ei_framework.api.coordination import Conflict, CoordinationMethod


class FixedMethodCoordinator:
    """Every robot answers every conflict with the same method."""

    def __init__(
        self, method: CoordinationMethod, fleet: _kernel.Fleet, *, use_reflexes: bool = True
    ) -> None:
        self.method = method
        self.fleet = fleet
        self.decisions = 0  # conflicts decided in Python (reflex conflicts are not counted here)
        for trigger in (_kernel.CONFLICT, _kernel.BLOCKED):
            reflex = method.reflex(trigger) if use_reflexes else None
            if reflex is None:
                fleet.set_reflex(-1, trigger, _kernel.REFLEX_ASK)
            else:
                fleet.set_reflex(
                    -1,
                    trigger,
                    reflex.kind,
                    reflex.duration_s,
                    reflex.speed,
                    reflex.angle_rad,
                    reflex.spread_rad,
                )

    def on_conflict(self, conflict: Conflict) -> None:
        """Hand the conflict to the method; guarantee that a manoeuvre follows so intervals stay paired."""
        self.decisions += 1
        self.method.respond(conflict)
        if self.fleet.manoeuvre_kinds[conflict.robot] == _kernel.MANOEUVRE_NONE:
            # A method may decide to carry on; a zero-length manoeuvre records that as an instant answer.
            self.fleet.begin_proceed(conflict.robot, 0.0)
