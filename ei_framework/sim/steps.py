"""The steps a robot task expands into: what the robot executes, one kernel command per step.

Tasks themselves are public (:mod:`ei_framework.api.tasks`: allocators return them); their steps are the
executor's business. The expansion follows the reference's BucketbotExample (alphabet-soup reference,
section 6): a station trip is drive to the bucket, pick it up, drive to the approach point on the station's
+y side, drive to the centre, have the station transfer, and leave to the exit point on the -y side.
The greedy world's trips route along its waypoint graph instead (``docs/greedy-world.md`` section 7): route
to the bucket's spot, pick it up, route to the station's centre waypoint, have the station transfer; its
graph's one-way queue makes the approach and the exit.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass

from ei_framework.world.letters import Letter


class StepKind(enum.Enum):
    """Step categories, used for time shares in the results."""

    MOVE = "move"
    PICKUP = "pickup"
    SETDOWN = "setdown"
    TRANSFER = "transfer"  # parked at a station, waiting for the letter or bundle

    # Members are singletons compared by identity, so identity hashing is consistent; Enum's own __hash__ is
    # a Python function (hash of the name), and the time shares look a kind up at every step of every robot.
    __hash__ = object.__hash__


@dataclass(frozen=True)
class MoveStep:
    """Drive to (x, y) with the reference's move behaviour."""

    x: float
    y: float
    kind: StepKind = StepKind.MOVE


@dataclass(frozen=True)
class RouteStep:
    """Route along the waypoint graph to waypoint ``waypoint``, stopping at every waypoint on the way."""

    waypoint: int
    kind: StepKind = StepKind.MOVE


@dataclass(frozen=True)
class PickupStep:
    """Pick up ``bucket`` (the robot has arrived at its centre)."""

    bucket: int
    kind: StepKind = StepKind.PICKUP


@dataclass(frozen=True)
class SetdownStep:
    """Set the carried bucket down; it now holds storage spot ``spot``."""

    spot: int
    kind: StepKind = StepKind.SETDOWN


@dataclass(frozen=True)
class WordTransferStep:
    """Ask word station ``station`` to take ``letter`` from the carried bucket, and wait."""

    station: int
    letter: Letter
    kind: StepKind = StepKind.TRANSFER


@dataclass(frozen=True)
class BundleTransferStep:
    """Ask letter station ``station`` to put a bundle of ``letter`` into the carried bucket, and wait."""

    station: int
    letter: Letter
    kind: StepKind = StepKind.TRANSFER


Step = MoveStep | RouteStep | PickupStep | SetdownStep | WordTransferStep | BundleTransferStep
