"""Letter types as small integers, and the random laws that make letters.

A letter type is a character a-z and a colour id 0-15. It is packed as ``character * 16 + colour`` (0 to
415) so that inventories are plain count arrays indexed by letter and matching is integer equality.
All randomness comes from a ``numpy.random.Generator`` passed in, so a seeded run is reproducible.
"""

from __future__ import annotations

from bisect import bisect_right
from collections.abc import Sequence

import numpy as np
import numpy.typing as npt

from ei_framework.world.config import MAX_COLOURS, WorldConfig

N_CHARACTERS = 26
"""Characters a-z."""

N_LETTER_TYPES = N_CHARACTERS * MAX_COLOURS
"""Distinct letter codes (416); the length of a per-letter count array."""

Letter = int
"""A packed letter code, ``character * 16 + colour``."""

_A = ord("a")


def encode(character: str | int, colour: int) -> Letter:
    """Pack a character ('a'-'z' or 0-25) and a colour id (0-15) into a letter code.

    Raises:
        ValueError: The character or the colour is out of range.
    """
    if isinstance(character, str):
        index = ord(character) - _A if len(character) == 1 else -1
    else:
        index = int(character)
    if not 0 <= index < N_CHARACTERS:
        raise ValueError(f"character={character!r} is invalid: must be one of a-z")
    if not 0 <= colour < MAX_COLOURS:
        raise ValueError(f"colour={colour!r} is invalid: must be in 0..{MAX_COLOURS - 1}")
    return index * MAX_COLOURS + colour


def character_index(letter: Letter) -> int:
    """The character of a letter as 0-25."""
    return letter // MAX_COLOURS


def character(letter: Letter) -> str:
    """The character of a letter as 'a'-'z'."""
    return chr(_A + letter // MAX_COLOURS)


def colour(letter: Letter) -> int:
    """The colour id of a letter."""
    return letter % MAX_COLOURS


def format_letter(letter: Letter) -> str:
    """Human-readable form, character then colour, e.g. ``'e3'``."""
    return f"{character(letter)}{colour(letter)}"


def parse_letter(text: str) -> Letter:
    """Inverse of :func:`format_letter`.

    Raises:
        ValueError: The text is not a character a-z followed by a colour id.
    """
    if len(text) < 2 or not text[1:].isdigit():
        raise ValueError(f"letter={text!r} is invalid: must be a character a-z followed by a colour id")
    return encode(text[0], int(text[1:]))


def format_letters(letters: Sequence[Letter]) -> str:
    """A word's letters joined by spaces, e.g. ``'c0 a2 t0'``, for logs and test messages."""
    return " ".join(format_letter(letter) for letter in letters)


class CumulativeLaw:
    """A discrete law sampled by walking its cumulative table, as the reference does.

    A uniform u in [0, 1) picks the first outcome whose cumulative probability exceeds u. If the table
    does not sum to exactly 1, the shortfall or excess falls on the last outcome, matching the reference
    (which keeps the colour table's rounding, summing to 1.001). ``normalise=True`` rescales first.
    """

    def __init__(self, probabilities: Sequence[float] | npt.NDArray[np.float64], *, normalise: bool = False):
        table = np.asarray(probabilities, dtype=np.float64)
        if table.ndim != 1 or table.size == 0 or np.any(table < 0) or not np.all(np.isfinite(table)):
            raise ValueError(f"probabilities={probabilities!r} is invalid: must be a non-empty vector >= 0")
        if normalise:
            table = table / table.sum()
        self._cumulative = np.cumsum(table)
        self._cumulative.flags.writeable = False
        # draw_one bisects this list: a scalar draw through numpy arrays costs several microseconds, and
        # the initial inventory makes some 1 400 of them per run. bisect_right on the same doubles finds
        # what searchsorted(side="right") finds.
        self._cumulative_list = self._cumulative.tolist()

    @property
    def n_outcomes(self) -> int:
        """Outcomes 0 .. n_outcomes - 1."""
        return self._cumulative.size

    def effective_probabilities(self) -> npt.NDArray[np.float64]:
        """Probabilities the sampler actually realises (differs from the table if it did not sum to 1)."""
        upper = np.minimum(self._cumulative, 1.0)
        upper[-1] = 1.0
        return np.diff(upper, prepend=0.0)

    def draw(self, rng: np.random.Generator, size: int) -> npt.NDArray[np.int64]:
        """Draw ``size`` independent outcomes."""
        u = rng.random(size)
        outcomes = np.searchsorted(self._cumulative, u, side="right")
        return np.minimum(outcomes, self.n_outcomes - 1)

    def draw_one(self, rng: np.random.Generator) -> int:
        """Draw one outcome: the same uniform, and so the same outcome, as ``draw(rng, 1)[0]``."""
        return min(bisect_right(self._cumulative_list, rng.random()), len(self._cumulative_list) - 1)


def word_letters(word: str, colours: CumulativeLaw, rng: np.random.Generator) -> tuple[Letter, ...]:
    """The letters of an order: each character of the word with an independently drawn colour.

    Raises:
        ValueError: The word contains a character outside a-z.
    """
    characters = np.frombuffer(word.encode("ascii"), dtype=np.uint8).astype(np.int64) - _A
    if characters.size == 0 or characters.min() < 0 or characters.max() >= N_CHARACTERS:
        raise ValueError(f"word={word!r} is invalid: must be a non-empty string of a-z")
    codes = characters * MAX_COLOURS + colours.draw(rng, characters.size)
    return tuple(int(code) for code in codes)


def bundle_letter(characters: CumulativeLaw, colours: CumulativeLaw, rng: np.random.Generator) -> Letter:
    """The letter type of a new bundle: character by dictionary frequency, colour by the colour law."""
    return characters.draw_one(rng) * MAX_COLOURS + colours.draw_one(rng)


def colour_law(config: WorldConfig) -> CumulativeLaw:
    """The colour law of a world, honouring its ``normalise_colour_probabilities`` switch."""
    return CumulativeLaw(config.colour_probabilities, normalise=config.normalise_colour_probabilities)
