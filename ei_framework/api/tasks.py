"""Robot tasks: what a task allocator assigns to an idle robot (public: allocators build and return them).

Each task names its bucket and what it claimed (a request, a bundle, a storage spot); the core expands it
into steps and runs them. Build tasks through the claims of :class:`~ei_framework.api.view.AllocatorView`,
which keep the warehouse's books; only :class:`Roam` claims nothing.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass

from ei_framework.world.orders import AvailableBundle, OpenRequest


class TaskKind(enum.Enum):
    """Task categories: the results' time shares and the ``task`` state feature count by them."""

    DELIVER = "deliver"  # bucket to a word station
    REPLENISH = "replenish"  # bucket to a letter station
    STORE = "store"  # bucket back to a storage spot
    ROAM = "roam"  # nothing to do: move out of the way

    # Members are singletons compared by identity, so identity hashing is consistent; Enum's own __hash__ is
    # a Python function (hash of the name), and the time shares look a kind up at every step of every robot.
    __hash__ = object.__hash__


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
