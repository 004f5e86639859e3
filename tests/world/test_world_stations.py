import math

import numpy as np
import pytest

from ei_framework.world.config import WorldConfig
from ei_framework.world.inventory import Inventory
from ei_framework.world.letters import encode
from ei_framework.world.stations import DropReason, LetterStation, WordStation

E3 = encode("e", 3)
A0 = encode("a", 0)
CENTRE = (195.0, 37.5)


def _word_station(config=None, letters=((E3, 2),)):
    config = config or WorldConfig()
    inv = Inventory(4, 52)
    for letter, copies in letters:
        inv.add(0, letter, copies)
    return WordStation(0, CENTRE, config, inv), inv


def test_one_request_becomes_a_transfer_two_seconds_later():
    station, inv = _word_station()
    station.assign_word((E3, A0))
    assert station.next_event_time() == math.inf
    station.request(robot=5, bucket=0, letter=E3, bucket_xy=CENTRE, now=10.0)
    assert station.next_event_time() == 10.0
    # The service starts: the letter leaves the bucket into its word and counts at once, as in the
    # reference; the robot is held for the 2 s.
    assert station.advance(10.0) == []
    assert inv.count(0, E3) == 1 and station.letters_placed == 1
    assert station.missing_letters() == [[A0]]
    assert station.next_event_time() == 12.0
    assert station.advance(11.99) == []
    (transfer,) = station.advance(12.0)
    assert (transfer.robot, transfer.bucket, transfer.letter) == (5, 0, E3)
    assert (transfer.started, transfer.finished, transfer.delivered) == (10.0, 12.0, True)
    assert not transfer.word_completed
    assert station.letters_placed == 1
    assert station.words_completed == station.letters_in_completed_words == 0  # (E3, A0) is not finished
    assert station.next_event_time() == math.inf


def test_word_completion_blocks_the_station_five_more_seconds():
    station, _ = _word_station(letters=((E3, 2),))
    station.assign_word((E3,))
    station.assign_word((E3,))
    station.request(1, 0, E3, CENTRE, now=0.0)
    station.request(2, 0, E3, CENTRE, now=0.5)  # queued behind the first
    assert station.advance(1.0) == []
    assert station.letters_placed == 1 and station.words_completed == 0  # complete, cleared at the end
    (first,) = station.advance(3.0)
    assert (first.robot, first.finished, first.word_completed) == (1, 2.0, True)
    assert station.words_completed == 1 and station.n_words == 1
    # Robot 1 is released at 2 s but the station is blocked until 2 + 5 = 7 s.
    assert station.next_event_time() == 7.0
    assert station.advance(6.99) == []
    assert station.advance(7.0) == []  # second service starts at 7
    (second,) = station.advance(100.0)
    assert (second.robot, second.started, second.finished) == (2, 7.0, 9.0)
    assert station.words_completed == 2 and station.letters_placed == 2
    assert station.n_words == 0


def test_letter_goes_into_the_first_word_that_needs_it():
    station, _ = _word_station(letters=((E3, 1),))
    station.assign_word((A0,))
    station.assign_word((A0, E3))
    station.assign_word((E3,))
    station.request(1, 0, E3, CENTRE, 0.0)
    station.advance(2.0)
    assert station.missing_letters() == [[A0], [A0], [E3]]


def test_requests_are_served_first_in_first_out():
    station, _ = _word_station(letters=((E3, 3),))
    station.assign_word((E3, E3, E3, A0))
    for robot, t in ((7, 1.0), (3, 1.5), (9, 1.5)):
        station.request(robot, 0, E3, CENTRE, t)
    assert station.pending_requests == 3
    transfers = station.advance(50.0)
    assert [(t.robot, t.started, t.finished) for t in transfers] == [(7, 1, 3), (3, 3, 5), (9, 5, 7)]


@pytest.mark.parametrize(
    ("letter", "xy", "word", "reason"),
    [
        (A0, CENTRE, (A0,), DropReason.LETTER_NOT_IN_BUCKET),
        (E3, (195.0, 43.0), (E3,), DropReason.OUT_OF_REACH),  # 5.5 from the centre
        (E3, CENTRE, (A0,), DropReason.NO_WORD_NEEDS_LETTER),
    ],
)
def test_unservable_request_is_dropped_silently_and_counted(letter, xy, word, reason):
    station, inv = _word_station()
    station.assign_word(word)
    station.request(1, 0, letter, xy, 0.0)
    assert station.advance(10.0) == []  # the robot is never released
    assert station.dropped_requests == 1 and station.drops[reason] == 1
    assert inv.count(0, E3) == 2 and station.letters_placed == 0
    assert station.next_event_time() == math.inf


def test_dropped_request_does_not_block_the_next():
    station, _ = _word_station()
    station.assign_word((E3,))
    station.request(1, 0, A0, CENTRE, 0.0)
    station.request(2, 0, E3, CENTRE, 0.0)
    (transfer,) = station.advance(2.0)
    assert (transfer.robot, transfer.started, transfer.finished) == (2, 0.0, 2.0)


def test_reach_is_inclusive_at_the_station_radius():
    station, _ = _word_station()
    station.assign_word((E3, E3))
    station.request(1, 0, E3, (195.0 - 3.0, 37.5 + 4.0), 0.0)  # exactly 5 away
    assert len(station.advance(2.0)) == 1


def test_clean_option_reports_refused_requests():
    station, _ = _word_station(config=WorldConfig(release_robot_on_unservable_request=True))
    station.assign_word((E3,))
    station.request(4, 0, A0, CENTRE, 1.0)
    (refusal,) = station.advance(1.0)
    assert (refusal.robot, refusal.delivered, refusal.reason) == (4, False, DropReason.LETTER_NOT_IN_BUCKET)
    assert (refusal.started, refusal.finished) == (1.0, 1.0)


def test_word_station_capacity():
    station, _ = _word_station()
    for _ in range(7):
        station.assign_word((A0,))
    assert not station.has_room
    with pytest.raises(ValueError, match="capacity"):
        station.assign_word((A0,))


def _letter_station(config=None):
    config = config or WorldConfig()
    inv = Inventory(3, 52)
    return LetterStation(1, (5.0, 150.0), config, inv), inv


def test_letter_station_puts_a_bundle_into_the_bucket_after_three_seconds():
    station, inv = _letter_station()
    station.receive_bundle(E3)
    station.request(2, 1, E3, np.array([5.0, 150.0]), now=4.0)
    assert station.advance(4.0) == []
    assert station.n_bundles == 0 and station.letters_held == 4 and inv.count(1, E3) == 0
    assert station.next_event_time() == 7.0
    (transfer,) = station.advance(7.0)
    assert (transfer.station, transfer.robot, transfer.bucket, transfer.finished) == (1, 2, 1, 7.0)
    assert inv.count(1, E3) == 4 and station.letters_held == 0
    assert (station.bundles_received, station.bundles_delivered) == (1, 1)


def test_letter_station_drops_full_buckets_and_missing_bundles():
    station, inv = _letter_station()
    inv.add(0, A0, 50)  # room for 2 letters, not a bundle of 4
    station.receive_bundle(E3)
    station.request(1, 0, E3, (5.0, 150.0), 0.0)
    station.request(2, 2, A0, (5.0, 150.0), 0.0)
    station.request(3, 2, E3, (5.0, 160.0), 0.0)
    assert station.advance(100.0) == []
    assert station.drops == {
        DropReason.BUCKET_FULL: 1,
        DropReason.NO_SUCH_BUNDLE: 1,
        DropReason.OUT_OF_REACH: 1,
    }
    assert station.bundles == [E3]


def test_letter_station_capacity():
    station, _ = _letter_station()
    for _ in range(7):
        station.receive_bundle(A0)
    with pytest.raises(ValueError, match="capacity"):
        station.receive_bundle(A0)


def test_advance_to_infinity_flushes_without_spinning():
    station, _ = _word_station()
    station.assign_word((E3, E3))
    station.request(1, 0, E3, CENTRE, 0.0)
    assert [t.finished for t in station.advance(math.inf)] == [2.0]
    assert station.advance(math.inf) == []


def test_letters_in_completed_words_count_each_finished_word_whole_when_it_finishes():
    station, _ = _word_station(letters=((E3, 2), (A0, 1)))
    station.assign_word((E3, A0, E3))
    station.assign_word((A0,))
    for robot, letter, now in ((1, E3, 0.0), (2, A0, 0.0), (3, E3, 0.0), (4, A0, 0.0)):
        station.request(robot, 0, letter, CENTRE, now=now)
    # The three letters of the first word take 2 s each (0-6 s); it finishes at 6 s, the station is then
    # blocked 5 s, and no A0 is left for the second word.
    station.advance(5.99)
    assert station.letters_placed == 3 and station.letters_in_completed_words == 0
    station.advance(6.0)
    assert station.words_completed == 1 and station.letters_in_completed_words == 3
    station.advance(100.0)
    assert station.words_completed == 1 and station.letters_in_completed_words == 3
