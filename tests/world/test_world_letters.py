import numpy as np
import pytest

from ei_framework.world.config import REFERENCE_COLOUR_PROBABILITIES, WorldConfig
from ei_framework.world.letters import (
    N_LETTER_TYPES,
    CumulativeLaw,
    bundle_letter,
    character,
    colour,
    colour_law,
    encode,
    format_letter,
    parse_letter,
    word_letters,
)


def test_encoding_is_character_times_16_plus_colour():
    assert encode("a", 0) == 0
    assert encode("e", 3) == 4 * 16 + 3 == 67
    assert encode("z", 15) == N_LETTER_TYPES - 1 == 415
    assert encode(4, 3) == 67
    assert (character(67), colour(67), format_letter(67)) == ("e", 3, "e3")
    assert parse_letter("z15") == 415
    assert all(parse_letter(format_letter(code)) == code for code in range(N_LETTER_TYPES))


@pytest.mark.parametrize(("char", "col"), [("A", 0), ("{", 0), ("ab", 0), (26, 0), ("a", 16), ("a", -1)])
def test_encoding_rejects_out_of_range(char, col):
    with pytest.raises(ValueError):
        encode(char, col)


def test_parse_rejects_malformed():
    for text in ("e", "3e", "ex", ""):
        with pytest.raises(ValueError):
            parse_letter(text)


def _within_bounds(counts, probabilities, n, sigmas=5.0):
    expected = n * np.asarray(probabilities)
    sd = np.sqrt(expected * (1 - np.asarray(probabilities)))
    return np.abs(counts - expected) <= sigmas * sd


def test_colour_law_frequencies_follow_the_reference_table():
    n = 1_000_000
    draws = colour_law(WorldConfig()).draw(np.random.default_rng(7), n)
    counts = np.bincount(draws, minlength=16)
    # Drawing from the raw cumulative table: colours 0-14 keep their printed probability and colour 15
    # gets what is left below 1, i.e. 1 - 0.983 = 0.017, not 0.018.
    expected = [*REFERENCE_COLOUR_PROBABILITIES[:15], 1 - sum(REFERENCE_COLOUR_PROBABILITIES[:15])]
    assert abs(expected[15] - 0.017) < 1e-12
    assert _within_bounds(counts, expected, n).all(), counts
    # ... and that is distinguishable from the printed 0.018 (1000 draws apart, sd ~ 130).
    assert not _within_bounds(counts[15:], [0.018], n)[0]


def test_normalised_colour_law_uses_the_rescaled_table():
    n = 1_000_000
    config = WorldConfig(normalise_colour_probabilities=True)
    counts = np.bincount(colour_law(config).draw(np.random.default_rng(8), n), minlength=16)
    expected = np.array(REFERENCE_COLOUR_PROBABILITIES) / 1.001
    assert _within_bounds(counts, expected, n).all(), counts


def test_effective_probabilities_report_the_realised_law():
    law = CumulativeLaw([0.5, 0.6])
    assert np.allclose(law.effective_probabilities(), [0.5, 0.5])
    law = CumulativeLaw([0.25, 0.25, 0.25])
    assert np.allclose(law.effective_probabilities(), [0.25, 0.25, 0.5])


def test_word_letters_keep_characters_and_draw_colours():
    rng = np.random.default_rng(1)
    law = colour_law(WorldConfig())
    letters = word_letters("banana", law, rng)
    assert "".join(character(letter) for letter in letters) == "banana"
    assert all(0 <= colour(letter) < 16 for letter in letters)
    many = [colour(letter) for _ in range(2000) for letter in word_letters("aaaaa", law, rng)]
    assert 0.27 < many.count(0) / len(many) < 0.32  # 0.296 +/- ~6 sd
    with pytest.raises(ValueError):
        word_letters("Banana", law, rng)
    with pytest.raises(ValueError):
        word_letters("", law, rng)


def test_bundle_letter_uses_character_and_colour_laws():
    rng = np.random.default_rng(2)
    chars = CumulativeLaw([0.0] * 4 + [1.0] + [0.0] * 21)  # always 'e'
    cols = CumulativeLaw([0.0, 0.0, 1.0])  # always colour 2
    assert {bundle_letter(chars, cols, rng) for _ in range(50)} == {encode("e", 2)}


def test_draws_are_deterministic_given_the_generator():
    law = colour_law(WorldConfig())
    a = law.draw(np.random.default_rng(3), 100)
    b = law.draw(np.random.default_rng(3), 100)
    assert (a == b).all()


def test_draw_one_is_the_first_of_a_vector_draw_and_handles_the_edges():
    # Boundaries by hand: u exactly on a cumulative value belongs to the next outcome (side="right"), and a
    # table summing below 1 puts the shortfall on the last outcome.
    law = CumulativeLaw([0.25, 0.25, 0.25])

    class Fixed:
        def __init__(self, u):
            self.u = u

        def random(self, size=None):
            return self.u if size is None else np.full(size, self.u)

    expected = {0.0: 0, 0.2499: 0, 0.25: 1, 0.5: 2, 0.7499: 2, 0.75: 2, 0.9999: 2}
    assert {u: law.draw_one(Fixed(u)) for u in expected} == expected
    # Against the vector path, draw for draw, over the reference colour table (sums to 1.001).
    colours = colour_law(WorldConfig())
    one, many = np.random.default_rng(11), np.random.default_rng(11)
    assert [colours.draw_one(one) for _ in range(2000)] == colours.draw(many, 2000).tolist()
