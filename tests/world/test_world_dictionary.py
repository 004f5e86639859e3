import re
import time
from importlib import resources

import numpy as np
import pytest

from ei_framework.world.dictionary import load_dictionary, parse_words

SHIPPED_WORDS = 115_188


def test_shipped_list_is_lowercase_a_to_z_only():
    text = resources.files("ei_framework.data").joinpath("words.txt").read_text("ascii")
    lines = text.splitlines()
    assert len(lines) == SHIPPED_WORDS
    assert all(re.fullmatch(r"[a-z]+", line) for line in lines)
    assert len(set(lines)) == len(lines)


def test_loaded_dictionary_statistics():
    d = load_dictionary()
    assert len(d) == SHIPPED_WORDS
    assert 8.6 < d.mean_length < 8.9  # 8.73 measured; the reference list has 8.32
    p = d.character_probabilities
    assert p.shape == (26,) and abs(p.sum() - 1) < 1e-12
    assert "abcdefghijklmnopqrstuvwxyz"[int(p.argmax())] == "e"
    assert 0.10 < p[4] < 0.13  # reference ~11.6 %
    assert 0.001 < p[ord("q") - 97] < 0.003  # reference ~0.18 %
    assert not p.flags.writeable


def test_character_frequencies_are_counted_over_all_letters():
    d = parse_words(b"aab\nba\nc\n")
    assert np.allclose(d.character_probabilities[:3], [3 / 6, 2 / 6, 1 / 6])
    assert d.words == ("aab", "ba", "c")
    assert d.mean_length == 2.0


@pytest.mark.parametrize(
    "text", [b"abc\nAbc\n", b"don't\n", b"caf\xc3\xa9\n", b"ab1\n", b"", b"\n\n", b"abc\r\n"]
)
def test_parse_rejects_anything_but_a_to_z(text):
    with pytest.raises(ValueError):
        parse_words(text)


def test_random_word_is_uniform_over_lines():
    d = parse_words(b"a\nb\nc\nd\n")
    rng = np.random.default_rng(5)
    counts = np.bincount([ord(d.random_word(rng)) - 97 for _ in range(8000)], minlength=4)
    assert (np.abs(counts - 2000) < 5 * np.sqrt(8000 * 0.25 * 0.75)).all()


def test_loading_is_fast_and_cached():
    load_dictionary.cache_clear()
    start = time.perf_counter()
    first = load_dictionary()
    cold = time.perf_counter() - start
    start = time.perf_counter()
    second = load_dictionary()
    warm = time.perf_counter() - start
    assert second is first
    assert cold < 0.15  # target 50 ms (measured ~15 ms); slack for loaded CI machines
    assert warm < 0.001
