"""The order side of the reference's simple example: the word backlog, and the word and letter managers.

The reference calls both managers every step. They only act when a station has room and there is work
(a backlog word, a required bundle), and those conditions change only at events: a word completed, a
bundle taken by a robot, a new word announced. So the simulation loop calls :func:`settle` whenever
something changed instead of every step. :func:`settle` repeats manager rounds (word manager, then letter
manager, as in the reference's update order) until a round changes nothing, which is what consecutive
reference steps do when nothing else happens in between; the reference needs one step per round (at
most 0.144 s each) to get there, here it is immediate. The random draws happen in the same order.
"""

from __future__ import annotations

from collections import Counter, deque
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from typing import Generic, TypeVar

import numpy as np
import numpy.typing as npt

from ei_framework.world.dictionary import Dictionary
from ei_framework.world.letters import N_LETTER_TYPES, CumulativeLaw, Letter, format_letters, word_letters
from ei_framework.world.stations import LetterStation, Station, WordStation

_S = TypeVar("_S", bound=Station)


@dataclass(frozen=True)
class Word:
    """An order: a dictionary word and its coloured letters."""

    text: str
    letters: tuple[Letter, ...]

    def __str__(self) -> str:
        return f"{self.text} ({format_letters(self.letters)})"


@dataclass(frozen=True)
class OpenRequest:
    """A letter some word station still needs brought to it."""

    letter: Letter
    station: int


@dataclass(frozen=True)
class AvailableBundle:
    """A bundle waiting at a letter station for a robot to bring a bucket."""

    letter: Letter
    station: int


class StationsWithRoom(Generic[_S]):
    """The stations of a manager that have room, in list order, without testing every station each round.

    Settling runs after every station wake-up, and on a large map most stations are full at any moment, so
    testing every station in every round would dominate it. A station gains room only when it says so (its
    room listeners); it is dropped from the candidates when a round finds it full, so the candidates always
    include every station with room and a round visits the same stations as a scan of all of them.
    """

    def __init__(self, stations: Sequence[_S]) -> None:
        self._stations = list(stations)
        self._position: dict[Station, int] = {station: k for k, station in enumerate(self._stations)}
        self._candidates = set(range(len(self._stations)))
        for station in self._stations:
            station.room_listeners.append(self._room_freed)

    def _room_freed(self, station: Station) -> None:
        self._candidates.add(self._position[station])

    def __iter__(self) -> Iterator[_S]:
        """Each station that has room when the iteration reaches it, in list order."""
        for k in sorted(self._candidates):
            station = self._stations[k]
            if station.has_room:
                yield station
            else:
                self._candidates.discard(k)


class WordBacklog:
    """The endless stream of orders: a fixed-size FIFO refilled with a random word whenever one is taken."""

    def __init__(
        self, dictionary: Dictionary, colours: CumulativeLaw, size: int, rng: np.random.Generator
    ) -> None:
        if size < 1:
            raise ValueError(f"number_of_words={size} is invalid: must be >= 1")
        self._dictionary = dictionary
        self._colours = colours
        self._rng = rng
        self._words: deque[Word] = deque(self._new_word() for _ in range(size))

    def _new_word(self) -> Word:
        text = self._dictionary.random_word(self._rng)
        return Word(text, word_letters(text, self._colours, self._rng))

    def __len__(self) -> int:
        return len(self._words)

    @property
    def words(self) -> list[Word]:
        """The waiting words, head first."""
        return list(self._words)

    def take(self) -> Word:
        """Remove the head word and append a fresh random one, so the backlog keeps its size."""
        word = self._words.popleft()
        self._words.append(self._new_word())
        return word


class LetterManager:
    """Orders bundles for the letters of new words and hands them to letter stations.

    A bundle brings ``bundle_size`` copies of a letter, so one bundle covers that many requests of it:
    the spare copies are booked as surplus, and later words consume surplus before ordering again. Like the
    reference, this ignores what the buckets already hold.
    """

    def __init__(self, stations: Sequence[LetterStation], bundle_size: int, rng: np.random.Generator) -> None:
        self._stations = StationsWithRoom(stations)
        self._bundle_size = bundle_size
        self._rng = rng
        self._required: deque[Letter] = deque()
        self._surplus: Counter[Letter] = Counter()
        self._available: list[AvailableBundle] = []

    @property
    def required(self) -> list[Letter]:
        """Bundles still to be handed to a letter station, oldest first."""
        return list(self._required)

    def surplus(self, letter: Letter) -> int:
        """Spare copies of a letter booked from bundles already ordered."""
        return self._surplus[letter]

    @property
    def available(self) -> list[AvailableBundle]:
        """Bundles at letter stations not yet claimed by a robot, in (random) offer order."""
        return list(self._available)

    def on_new_word(self, letters: Sequence[Letter]) -> None:
        """Book the letters of a word just given to a word station."""
        for letter in letters:
            if self._surplus[letter] > 0:
                self._surplus[letter] -= 1
            else:
                self._required.append(letter)
                self._surplus[letter] += self._bundle_size - 1

    def update(self) -> int:
        """One reference step: each letter station with room gets the next required bundle.

        Returns:
            Bundles handed out.
        """
        if not self._required:
            return 0  # the usual case; spares walking the candidate stations
        handed = 0
        for station in self._stations:
            if not self._required:
                break
            letter = self._required.popleft()
            station.receive_bundle(letter)
            position = reference_insert_position(self._rng, len(self._available))
            self._available.insert(position, AvailableBundle(letter, station.index))
            handed += 1
        return handed

    def take_available(self, index: int) -> AvailableBundle:
        """Claim an offered bundle for a robot task; it stays in the station's stock until served."""
        return self._available.pop(index)

    def return_available(self, bundle: AvailableBundle) -> None:
        """Offer again a bundle whose task was aborted, first in the list, as the reference does."""
        self._available.insert(0, bundle)

    def append_available(self, bundle: AvailableBundle) -> None:
        """Offer a bundle again at the end of the list, as the greedy reference gives bundles back."""
        self._available.append(bundle)


def reference_insert_position(rng: np.random.Generator, length: int) -> int:
    """Where the reference inserts a new entry into a list of ``length`` entries.

    Uniform over the existing positions, so never after the last entry of a non-empty list (and at 0 into
    an empty one).
    """
    return int(rng.integers(length)) if length else 0


class WordOrderManager:
    """Gives backlog words to word stations and keeps the list of open letter requests.

    Open requests are inserted at uniformly random positions, so a manager scanning the list front to
    back picks requests in random order, as the reference does.
    """

    def __init__(
        self,
        backlog: WordBacklog,
        stations: Sequence[WordStation],
        letter_manager: LetterManager | None,
        rng: np.random.Generator,
    ) -> None:
        self._backlog = backlog
        self._stations = StationsWithRoom(stations)
        self._letter_manager = letter_manager
        self._rng = rng
        self._open: list[OpenRequest] = []
        # The letters of ``_open``, position for position: list.index on plain ints scans in C, which is
        # what makes first_request_for cheap on long request lists (thousands on the scaled map).
        self._open_letter_list: list[Letter] = []
        self._open_letters: Counter[Letter] = Counter()
        # The same counts as an array, for allocators that test whole buckets against the requests at once.
        self._requested = np.zeros(N_LETTER_TYPES, dtype=np.int64)
        self.words_assigned = 0

    @property
    def open_requests(self) -> list[OpenRequest]:
        """Letters still to be brought to word stations, in (random) list order."""
        return list(self._open)

    @property
    def has_open_requests(self) -> bool:
        """Whether any letter is still to be brought (without copying the list, as open_requests does)."""
        return bool(self._open)

    @property
    def requested_letters(self) -> npt.NDArray[np.int64]:
        """Open requests per letter, shape (416,), read-only (a view: it follows the list)."""
        view = self._requested.view()
        view.flags.writeable = False
        return view

    def is_requested(self, letter: Letter) -> bool:
        """Whether some open request asks for this letter (constant time, for inventory scans)."""
        return self._open_letters[letter] > 0

    def first_request_for(self, letter: Letter) -> int:
        """Index of the first open request for a letter in list order, -1 if there is none."""
        if not self.is_requested(letter):
            return -1
        return self._open_letter_list.index(letter)

    def take_open_request(self, index: int) -> OpenRequest:
        """Claim an open request for a robot task."""
        request = self._open.pop(index)
        del self._open_letter_list[index]
        self._open_letters[request.letter] -= 1
        self._requested[request.letter] -= 1
        return request

    def return_open_request(self, request: OpenRequest) -> None:
        """Reopen a request whose task was aborted, first in the list, as the reference does."""
        self._open.insert(0, request)
        self._open_letter_list.insert(0, request.letter)
        self._open_letters[request.letter] += 1
        self._requested[request.letter] += 1

    def append_open_request(self, request: OpenRequest) -> None:
        """Reopen a request at the end of the list, as the greedy reference gives requests back."""
        self._open.append(request)
        self._open_letter_list.append(request.letter)
        self._open_letters[request.letter] += 1
        self._requested[request.letter] += 1

    def requeue_open_request(self, index: int) -> OpenRequest:
        """Move an open request to the end of the list (the greedy reference's take and give back)."""
        # The counts do not change: the greedy world does this at nearly every idle robot's request.
        request = self._open.pop(index)
        self._open.append(request)
        self._open_letter_list.append(self._open_letter_list.pop(index))
        return request

    def update(self) -> int:
        """One reference step: each word station with room gets the backlog head word.

        Returns:
            Words handed out.
        """
        handed = 0
        for station in self._stations:
            word = self._backlog.take()
            station.assign_word(word.letters)
            for letter in word.letters:
                position = reference_insert_position(self._rng, len(self._open))
                self._open.insert(position, OpenRequest(letter, station.index))
                self._open_letter_list.insert(position, letter)
                self._open_letters[letter] += 1
                self._requested[letter] += 1
            if self._letter_manager is not None:
                self._letter_manager.on_new_word(word.letters)
            handed += 1
        self.words_assigned += handed
        return handed


def settle(word_manager: WordOrderManager, letter_manager: LetterManager) -> int:
    """Run manager rounds in the reference's order until one changes nothing; call after any state change.

    Returns:
        Words plus bundles handed out.
    """
    total = 0
    while changed := word_manager.update() + letter_manager.update():
        total += changed
    return total
