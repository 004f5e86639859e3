"""The word list orders are drawn from, and its character frequencies.

The shipped list is SCOWL's ``american-english-large`` filtered to the letters a-z (origin and licence in
``ei_framework/data/WORDS_LICENSE.md``). It is loaded once per process and cached, because every world of
a sweep shares it and re-reading 1.6 MB per run would dominate short runs.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

import numpy as np
import numpy.typing as npt

from ei_framework.world.letters import N_CHARACTERS, CumulativeLaw

_A = ord("a")
_NEWLINE = ord("\n")


@dataclass(frozen=True)
class Dictionary:
    """An immutable word list.

    Attributes:
        words: The words, each a non-empty string of a-z.
        character_probabilities: Share of each character a-z among all letters of all words, shape (26,).
    """

    words: tuple[str, ...]
    character_probabilities: npt.NDArray[np.float64]

    def __len__(self) -> int:
        return len(self.words)

    @property
    def mean_length(self) -> float:
        """Mean word length, letters."""
        return sum(map(len, self.words)) / len(self.words)

    def character_law(self) -> CumulativeLaw:
        """The law bundles draw their character from (the reference uses the dictionary's frequencies)."""
        return CumulativeLaw(self.character_probabilities)

    def random_word(self, rng: np.random.Generator) -> str:
        """A word drawn uniformly from the lines of the list."""
        return self.words[int(rng.integers(len(self.words)))]


def parse_words(text: bytes) -> Dictionary:
    """Build a dictionary from newline-separated words.

    Raises:
        ValueError: The text holds no word, or a line that is not lower-case a-z only.
    """
    # One histogram of the raw bytes both validates the text and gives the character counts.
    histogram = np.bincount(np.frombuffer(text, dtype=np.uint8), minlength=256)
    counts = histogram[_A : _A + N_CHARACTERS].astype(np.float64)
    histogram[_A : _A + N_CHARACTERS] = 0
    histogram[_NEWLINE] = 0
    if histogram.any():
        bad = next(line for line in text.split(b"\n") if line.strip(b"abcdefghijklmnopqrstuvwxyz"))
        raise ValueError(f"word list line {bad!r} is invalid: words must consist of a-z only")
    words = tuple(text.decode("ascii").split())
    if not words:
        raise ValueError("word list is invalid: must hold at least one word")
    probabilities = counts / counts.sum()
    probabilities.flags.writeable = False
    return Dictionary(words, probabilities)


@functools.cache
def load_dictionary(path: Path | None = None) -> Dictionary:
    """Load a word list (default: the shipped one), once per path per process."""
    if path is None:
        text = resources.files("ei_framework.data").joinpath("words.txt").read_bytes()
    else:
        text = Path(path).read_bytes()
    return parse_words(text)
