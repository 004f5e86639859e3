import numpy as np
import pytest

from ei_framework.world.config import WorldConfig
from ei_framework.world.dictionary import parse_words
from ei_framework.world.inventory import Inventory
from ei_framework.world.letters import N_LETTER_TYPES, CumulativeLaw, character, encode
from ei_framework.world.orders import (
    AvailableBundle,
    LetterManager,
    OpenRequest,
    WordBacklog,
    WordOrderManager,
    settle,
)
from ei_framework.world.stations import LetterStation, WordStation

A0, B0, C0 = encode("a", 0), encode("b", 0), encode("c", 0)
ONE_COLOUR = CumulativeLaw([1.0])


def _world(n_word=3, n_letter=2, words=b"ab\nc\n", seed=0, config=None):
    config = config or WorldConfig(n_word_stations=n_word, n_letter_stations=n_letter)
    rng = np.random.default_rng(seed)
    inv = Inventory(4, 52)
    word_stations = [WordStation(i, (195.0, 10.0 * (i + 1)), config, inv) for i in range(n_word)]
    letter_stations = [LetterStation(i, (5.0, 10.0 * (i + 1)), config, inv) for i in range(n_letter)]
    backlog = WordBacklog(parse_words(words), ONE_COLOUR, config.number_of_words, rng)
    letters = LetterManager(letter_stations, config.bundle_size, rng)
    orders = WordOrderManager(backlog, word_stations, letters, rng)
    return orders, letters, backlog, word_stations, letter_stations


def test_backlog_is_endless_and_keeps_its_size():
    _, _, backlog, _, _ = _world()
    assert len(backlog) == 10
    head = backlog.words[0]
    second = backlog.words[1]
    assert backlog.take() == head
    assert backlog.words[0] == second and len(backlog) == 10
    for _ in range(100):
        word = backlog.take()
        assert word.text in ("ab", "c")
        assert "".join(character(letter) for letter in word.letters) == word.text
    assert len(backlog) == 10


def test_one_word_per_station_per_call_from_the_backlog_head():
    orders, _, backlog, stations, _ = _world()
    expected = [w.letters for w in backlog.words[:3]]
    assert orders.update() == 3
    assert [s.words for s in stations] == [[expected[0]], [expected[1]], [expected[2]]]
    assert len(backlog) == 10
    orders.update()
    assert [s.n_words for s in stations] == [2, 2, 2]


def test_full_stations_get_no_word():
    orders, letters, _, stations, _ = _world()
    for _ in range(7):
        stations[1].assign_word((A0,))
    assert orders.update() == 2
    assert [s.n_words for s in stations] == [1, 7, 1]
    settle(orders, letters)
    assert [s.n_words for s in stations] == [7, 7, 7]
    assert orders.update() == 0
    assert orders.words_assigned == 14


def test_open_requests_are_the_letters_of_assigned_words():
    orders, _, _, stations, _ = _world()
    orders.update()
    expected = sorted((letter, s.index) for s in stations for w in s.words for letter in w)
    assert sorted((r.letter, r.station) for r in orders.open_requests) == expected


def test_open_requests_are_inserted_at_uniform_random_positions():
    # The reference inserts uniformly over the existing positions, never after the last entry. One station,
    # word "abc": a goes into the empty list, b in front of it (the only position), and c in front of b or
    # of a with probability 1/2 each; a stays last.
    fronts = 0
    trials = 2000
    for seed in range(trials):
        orders, *_ = _world(n_word=1, words=b"abc\n", seed=seed)
        orders.update()
        order = [r.letter for r in orders.open_requests]
        assert order in ([C0, B0, A0], [B0, C0, A0])
        fronts += order[0] == C0
    assert abs(fronts - trials / 2) < 5 * np.sqrt(trials / 4)


def test_claiming_open_requests():
    orders, *_ = _world(n_word=1, words=b"ab\n")
    orders.update()
    assert orders.is_requested(A0) and not orders.is_requested(C0)
    index = orders.first_request_for(A0)
    assert orders.take_open_request(index) == OpenRequest(A0, 0)
    assert not orders.is_requested(A0)
    assert orders.first_request_for(A0) == -1


def test_surplus_of_an_earlier_bundle_is_consumed_first():
    _, letters, *_ = _world()
    letters.on_new_word((A0, A0, B0, A0, A0, A0))
    # a: order (surplus 3), use surplus 2, 1, 0, then order again (surplus 3). b: order (surplus 3).
    assert letters.required == [A0, B0, A0]
    assert (letters.surplus(A0), letters.surplus(B0)) == (3, 3)
    letters.on_new_word((B0, B0, B0, B0))
    assert letters.required == [A0, B0, A0, B0]
    assert letters.surplus(B0) == 3


def test_letter_manager_ignores_bucket_contents():
    # The reference orders bundles regardless of what the buckets already hold.
    _, letters, _, _, letter_stations = _world()
    letter_stations[0]._inventory.add(0, A0, 52)
    letters.on_new_word((A0,))
    assert letters.required == [A0]


def test_bundles_go_one_per_letter_station_per_call():
    _, letters, _, _, stations = _world(n_letter=2)
    letters.on_new_word((A0, B0, C0))
    assert letters.update() == 2
    assert [s.bundles for s in stations] == [[A0], [B0]]
    assert letters.required == [C0]
    assert sorted(b.letter for b in letters.available) == [A0, B0]
    assert letters.update() == 1
    assert [s.bundles for s in stations] == [[A0, C0], [B0]]
    assert letters.update() == 0


def test_bundles_skip_full_letter_stations():
    _, letters, _, _, stations = _world(n_letter=2)
    for _ in range(7):
        stations[0].receive_bundle(C0)
    letters.on_new_word((A0, B0))
    assert letters.update() == 1
    assert stations[1].bundles == [A0]
    assert letters.required == [B0]


def test_available_bundle_is_inserted_at_random_positions_and_claimable():
    # As open requests: uniformly over the existing positions, never after the last. One bundle per letter
    # station: a (station 0) into the empty list, b (station 1) in front of it, c (station 2) in front of b
    # or of a with probability 1/2 each.
    fronts = 0
    trials = 2000
    for seed in range(trials):
        _, letters, _, _, _ = _world(n_letter=3, seed=seed)
        letters.on_new_word((A0, B0, C0))
        assert letters.update() == 3
        order = [b.letter for b in letters.available]
        assert order in ([C0, B0, A0], [B0, C0, A0])
        fronts += order[0] == C0
    assert abs(fronts - trials / 2) < 5 * np.sqrt(trials / 4)
    assert letters.take_available(0) in (AvailableBundle(C0, 2), AvailableBundle(B0, 1))
    assert len(letters.available) == 2


def test_word_manager_tells_the_letter_manager():
    orders, letters, *_ = _world(n_word=1, words=b"ab\n")
    orders.update()
    assert letters.required == [A0, B0]


def test_settle_fills_every_station():
    orders, letters, backlog, word_stations, letter_stations = _world(
        n_word=3, n_letter=2, words=b"abcdefgh\n"
    )
    handed = settle(orders, letters)
    assert [s.n_words for s in word_stations] == [7, 7, 7]
    assert [s.n_bundles for s in letter_stations] == [7, 7]
    assert handed == 21 + 14
    # 21 words need each of the 8 letters 21 times: ceil(21 / 4) = 6 bundles each, 48 in all, 14 handed out.
    assert len(letters.required) == 48 - 14
    assert len(backlog) == 10
    assert settle(orders, letters) == 0


def test_requested_letters_counts_the_open_requests_per_letter_through_every_change():
    orders, *_ = _world(n_word=2, words=b"aab\n")

    def expected() -> list[int]:
        counts = [0] * N_LETTER_TYPES
        for request in orders.open_requests:
            counts[request.letter] += 1
        return counts

    assert orders.requested_letters.tolist() == [0] * N_LETTER_TYPES
    orders.update()  # two words "aab": a twice and b once each
    assert orders.requested_letters[A0] == 4 and orders.requested_letters[B0] == 2
    assert orders.requested_letters.tolist() == expected()
    orders.requeue_open_request(0)
    taken = orders.take_open_request(1)
    assert orders.requested_letters.tolist() == expected()
    orders.return_open_request(taken)
    orders.append_open_request(orders.take_open_request(0))
    assert orders.requested_letters.tolist() == expected()
    with pytest.raises(ValueError):
        orders.requested_letters[A0] = 0  # read-only


def test_backlog_rejects_empty_size():
    with pytest.raises(ValueError, match="number_of_words"):
        WordBacklog(parse_words(b"a\n"), ONE_COLOUR, 0, np.random.default_rng())


def test_the_greedy_give_backs_append_at_the_end():
    # The greedy reference gives requests and bundles back at the end of their lists (its failed searches
    # rotate a request there); the simple world's return_* put them first.
    orders, letters, *_ = _world(n_word=1, words=b"ab\n")
    orders.update()
    first, second = orders.open_requests
    assert orders.requeue_open_request(0) == first
    assert orders.open_requests == [second, first]
    taken = orders.take_open_request(1)
    assert not orders.is_requested(taken.letter)
    orders.append_open_request(taken)
    assert orders.open_requests == [second, first] and orders.first_request_for(taken.letter) == 1
    letters.on_new_word((A0, B0))
    letters.update()
    bundle = letters.take_available(0)
    letters.append_available(bundle)
    assert letters.available[-1] == bundle
