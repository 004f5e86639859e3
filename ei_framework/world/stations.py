"""Word stations (letters leave buckets into words) and letter stations (bundles go into buckets).

Stations are event-driven: a parked robot files a request, the station serves its FIFO one request at a
time, and the simulation loop asks for :meth:`Station.next_event_time` and calls :meth:`Station.advance`
when that time is reached. The reference polls stations every step and starts a service at the first
step after the station becomes free; here a service starts exactly when the station becomes free, which
is earlier by less than one step (at most 0.144 s).

A word station moves the letter from the bucket into its word when the service starts, and counts it as
placed then, as the reference does; the 2 s that follow only hold the robot, and a word the letter
completed is cleared when they end. A letter station takes the bundle from its stock at the start and
puts it into the bucket at the end, so the bundle is *in transit* in between and letters are conserved at
every instant. Nobody else can touch the bucket during a service: its robot is parked and held.
"""

from __future__ import annotations

import enum
import math
from collections import Counter, deque
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ei_framework.world.config import WorldConfig
from ei_framework.world.inventory import Inventory
from ei_framework.world.letters import Letter, format_letter


class DropReason(enum.Enum):
    """Why a station could not serve a request (the reference drops such requests silently)."""

    OUT_OF_REACH = "bucket farther than the station radius from the station centre"
    LETTER_NOT_IN_BUCKET = "the bucket holds no copy of the letter"
    NO_WORD_NEEDS_LETTER = "no word assigned to the station still needs the letter"
    NO_SUCH_BUNDLE = "the station holds no bundle of the letter"
    BUCKET_FULL = "the bucket has no room for a bundle"


@dataclass(frozen=True)
class Transfer:
    """A finished service (or, with ``release_robot_on_unservable_request``, a refused one).

    Attributes:
        station: Index of the station among its kind.
        robot: The robot that filed the request; it is free to go from ``finished`` on.
        bucket: The bucket the robot carries.
        letter: The letter moved (one letter to a word, or a bundle of copies into the bucket).
        started: When the service began, s.
        finished: When the robot is released, s.
        delivered: False when the request was refused (then ``reason`` says why and nothing moved).
        word_completed: The letter completed a word (word stations only).
        reason: Why the request was refused, None if delivered.
    """

    station: int
    robot: int
    bucket: int
    letter: Letter
    started: float
    finished: float
    delivered: bool = True
    word_completed: bool = False
    reason: DropReason | None = None


@dataclass(frozen=True)
class _Request:
    robot: int
    bucket: int
    letter: Letter
    bucket_x: float
    bucket_y: float
    filed: float


@dataclass(frozen=True)
class _Service:
    request: _Request
    started: float
    ends: float


class Station:
    """The request FIFO and clock shared by both station kinds; subclasses say what a service moves."""

    def __init__(self, index: int, xy: npt.ArrayLike, config: WorldConfig, inventory: Inventory) -> None:
        self.index = index
        self.xy: npt.NDArray[np.float64] = np.array(xy, dtype=np.float64)
        self.xy.flags.writeable = False
        self._config = config
        self._inventory = inventory
        self._queue: deque[_Request] = deque()
        self._current: _Service | None = None
        self._free_at = -math.inf
        self.drops: Counter[DropReason] = Counter()
        # Called with the station whenever it gains room (a word completed, a bundle taken): the managers
        # that fill stations then look only at stations that may have room instead of all of them.
        self.room_listeners: list[Callable[[Station], None]] = []

    @property
    def dropped_requests(self) -> int:
        """Requests refused so far (their robots wait forever unless the clean option is on)."""
        return sum(self.drops.values())

    @property
    def pending_requests(self) -> int:
        """Requests waiting in the FIFO, not counting the one in service."""
        return len(self._queue)

    @property
    def busy(self) -> bool:
        """Whether a transfer is in progress."""
        return self._current is not None

    @property
    def has_room(self) -> bool:
        """Whether the station's manager may give it more work (a word, a bundle)."""
        raise NotImplementedError

    def request(self, robot: int, bucket: int, letter: Letter, bucket_xy: npt.ArrayLike, now: float) -> None:
        """File a request of a robot parked with its bucket at ``bucket_xy``.

        The position is checked when the request is served; the robot stays parked while it waits, so
        its position at filing is its position at service.
        """
        x, y = np.asarray(bucket_xy, dtype=np.float64).reshape(2).tolist()
        self._queue.append(_Request(robot, bucket, letter, x, y, float(now)))

    def next_event_time(self) -> float:
        """When this station next changes state by itself, s; inf if it waits for requests."""
        if self._current is not None:
            return self._current.ends
        if self._queue:
            return max(self._free_at, self._queue[0].filed)
        return math.inf

    def advance(self, now: float) -> list[Transfer]:
        """Process every station event up to and including ``now``; return the transfers that ended."""
        done: list[Transfer] = []
        while (at := self.next_event_time()) <= now and at < math.inf:
            if self._current is not None:
                service, self._current = self._current, None
                done.append(self._finish(service))
                continue
            request = self._queue.popleft()
            reason = self._refusal(request)
            if reason is None:
                self._current = _Service(request, at, at + self._take(request, at))
                continue
            self.drops[reason] += 1
            self._free_at = at
            if self._config.release_robot_on_unservable_request:
                done.append(
                    Transfer(
                        self.index,
                        request.robot,
                        request.bucket,
                        request.letter,
                        at,
                        at,
                        delivered=False,
                        reason=reason,
                    )
                )
        return done

    def _room_freed(self) -> None:
        for listener in self.room_listeners:
            listener(self)

    def _in_reach(self, request: _Request) -> bool:
        distance = math.hypot(request.bucket_x - float(self.xy[0]), request.bucket_y - float(self.xy[1]))
        return distance <= self._config.station_radius

    def _refusal(self, request: _Request) -> DropReason | None:
        raise NotImplementedError

    def _take(self, request: _Request, at: float) -> float:
        """Remove the goods from their source when the service starts at ``at``; return its duration, s."""
        raise NotImplementedError

    def _finish(self, service: _Service) -> Transfer:
        """End the service: deliver what is still in transit, set ``_free_at``, describe the transfer."""
        raise NotImplementedError


class WordStation(Station):
    """A pick station: takes letters out of parked buckets into the words assigned to it."""

    def __init__(self, index: int, xy: npt.ArrayLike, config: WorldConfig, inventory: Inventory) -> None:
        super().__init__(index, xy, config, inventory)
        # Per word: its letters, and the letters it still misses (a multiset as a list).
        self._words: list[tuple[tuple[Letter, ...], list[Letter]]] = []
        self._target_word = -1
        # Letters moved into words, each counted when its transfer starts (the paper's measure).
        self.letters_placed = 0
        # When each was placed, s: the letters-over-time curves (one float per letter, not per step).
        self.placement_times: list[float] = []
        self.words_completed = 0
        # Their letters, counted when the word completes: Java's runner reports this beside the words.
        self.letters_in_completed_words = 0

    @property
    def n_words(self) -> int:
        """Words assigned and not yet complete."""
        return len(self._words)

    @property
    def has_room(self) -> bool:
        """Whether the station can take another word."""
        return len(self._words) < self._config.word_station_capacity

    @property
    def words(self) -> list[tuple[Letter, ...]]:
        """The letters of each assigned word, in assignment order."""
        return [letters for letters, _ in self._words]

    def missing_letters(self) -> list[list[Letter]]:
        """The letters each assigned word still misses."""
        return [list(missing) for _, missing in self._words]

    def assign_word(self, letters: tuple[Letter, ...]) -> None:
        """Give the station a new word to assemble.

        Raises:
            ValueError: The station is at capacity or the word is empty.
        """
        if not self.has_room:
            capacity = self._config.word_station_capacity
            raise ValueError(f"word station {self.index} is at capacity ({capacity})")
        if not letters:
            raise ValueError("a word must have at least one letter")
        self._words.append((tuple(letters), list(letters)))

    def needs(self, letter: Letter) -> bool:
        """Whether some assigned word still misses this letter."""
        return self._first_word_needing(letter) >= 0

    def _first_word_needing(self, letter: Letter) -> int:
        return next((i for i, (_, missing) in enumerate(self._words) if letter in missing), -1)

    def _refusal(self, request: _Request) -> DropReason | None:
        if not self._in_reach(request):
            return DropReason.OUT_OF_REACH
        if not self._inventory.has(request.bucket, request.letter):
            return DropReason.LETTER_NOT_IN_BUCKET
        if not self.needs(request.letter):
            return DropReason.NO_WORD_NEEDS_LETTER
        return None

    def _take(self, request: _Request, at: float) -> float:
        # As in the reference, the letter reaches its word, and counts as placed, when the transfer starts.
        self._target_word = self._first_word_needing(request.letter)
        self._inventory.remove(request.bucket, request.letter)
        self._words[self._target_word][1].remove(request.letter)
        self.letters_placed += 1
        self.placement_times.append(at)
        return self._config.bucket_to_letter_time

    def _finish(self, service: _Service) -> Transfer:
        request = service.request
        letters, missing = self._words[self._target_word]
        completed = not missing
        self._free_at = service.ends
        if completed:
            del self._words[self._target_word]
            self.words_completed += 1
            self.letters_in_completed_words += len(letters)
            self._free_at += self._config.word_completion_time
            self._room_freed()
        return Transfer(
            self.index,
            request.robot,
            request.bucket,
            request.letter,
            service.started,
            service.ends,
            word_completed=completed,
        )

    def __repr__(self) -> str:
        return (
            f"WordStation({self.index}, words={self.n_words}, queue={self.pending_requests}, "
            f"placed={self.letters_placed}, completed={self.words_completed})"
        )


class LetterStation(Station):
    """A replenishment station: puts bundles the letter manager assigned to it into parked buckets."""

    def __init__(self, index: int, xy: npt.ArrayLike, config: WorldConfig, inventory: Inventory) -> None:
        super().__init__(index, xy, config, inventory)
        self._bundles: list[Letter] = []
        self.bundles_received = 0
        self.bundles_delivered = 0

    @property
    def bundles(self) -> list[Letter]:
        """Letters of the bundles in stock, in arrival order (the one in transit excluded)."""
        return list(self._bundles)

    @property
    def n_bundles(self) -> int:
        """Bundles in stock; the capacity counts these."""
        return len(self._bundles)

    @property
    def has_room(self) -> bool:
        """Whether the station can take another bundle."""
        return len(self._bundles) < self._config.letter_station_capacity

    @property
    def letters_held(self) -> int:
        """Letters at the station: stock plus the bundle in transit; the station term of conservation."""
        in_transit = int(self._current is not None)
        return (len(self._bundles) + in_transit) * self._config.bundle_size

    def receive_bundle(self, letter: Letter) -> None:
        """Take a new bundle into stock (it is created here: this is the only source of new letters).

        Raises:
            ValueError: The station is at capacity.
        """
        if not self.has_room:
            raise ValueError(
                f"letter station {self.index} is at capacity ({self._config.letter_station_capacity}); "
                f"cannot take {format_letter(letter)}"
            )
        self._bundles.append(letter)
        self.bundles_received += 1

    def _refusal(self, request: _Request) -> DropReason | None:
        if not self._in_reach(request):
            return DropReason.OUT_OF_REACH
        if request.letter not in self._bundles:
            return DropReason.NO_SUCH_BUNDLE
        if not self._inventory.has_room_for(request.bucket, self._config.bundle_size):
            return DropReason.BUCKET_FULL
        return None

    def _take(self, request: _Request, at: float) -> float:
        self._bundles.remove(request.letter)
        self._room_freed()
        return self._config.letter_to_bucket_time

    def _finish(self, service: _Service) -> Transfer:
        request = service.request
        self._inventory.add(request.bucket, request.letter, self._config.bundle_size)
        self.bundles_delivered += 1
        self._free_at = service.ends
        return Transfer(
            self.index, request.robot, request.bucket, request.letter, service.started, service.ends
        )

    def __repr__(self) -> str:
        return (
            f"LetterStation({self.index}, bundles={self.n_bundles}, queue={self.pending_requests}, "
            f"delivered={self.bundles_delivered})"
        )
