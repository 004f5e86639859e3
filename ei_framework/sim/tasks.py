"""Robot tasks (what the allocator assigns) and the steps they expand into (what the robot executes).

The expansion follows the reference's BucketbotExample (alphabet-soup reference, section 6): a station trip
is drive to the bucket, pick it up, drive to the approach point on the station's +y side, drive to the
centre, have the station transfer, and leave to the exit point on the -y side.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass

from ei_framework.world.letters import Letter
from ei_framework.world.orders import AvailableBundle, OpenRequest


class TaskKind(enum.Enum):
    """Task categories, used for time shares in the results."""

    DELIVER = "deliver"  # bucket to a word station
    REPLENISH = "replenish"  # bucket to a letter station
    STORE = "store"  # bucket back to a storage spot
    ROAM = "roam"  # nothing to do: move out of the way


@dataclass(frozen=True)
class DeliverLetter:
    """Take ``bucket`` to word station ``request.station`` and have ``request.letter`` moved into a word."""

    bucket: int
    request: OpenRequest
    kind: TaskKind = TaskKind.DELIVER


@dataclass(frozen=True)
class FetchBundle:
    """Take ``bucket`` to letter station ``bundle.station`` and have the bundle put into it."""

    bucket: int
    bundle: AvailableBundle
    kind: TaskKind = TaskKind.REPLENISH


@dataclass(frozen=True)
class StoreBucket:
    """Set the carried bucket down at storage spot ``spot`` (already reserved for it)."""

    bucket: int
    spot: int
    kind: TaskKind = TaskKind.STORE


@dataclass(frozen=True)
class Roam:
    """Drive to (x, y), map units, to get out of the way."""

    x: float
    y: float
    kind: TaskKind = TaskKind.ROAM


Task = DeliverLetter | FetchBundle | StoreBucket | Roam


class StepKind(enum.Enum):
    """Step categories, used for time shares in the results."""

    MOVE = "move"
    PICKUP = "pickup"
    SETDOWN = "setdown"
    TRANSFER = "transfer"  # parked at a station, waiting for the letter or bundle


@dataclass(frozen=True)
class MoveStep:
    """Drive to (x, y) with the reference's move behaviour."""

    x: float
    y: float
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


Step = MoveStep | PickupStep | SetdownStep | WordTransferStep | BundleTransferStep
