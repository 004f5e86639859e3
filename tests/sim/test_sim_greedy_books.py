"""Whole greedy runs (``world=greedy``: the 400-s warm-up and 600 measured s): what no step may lose.

``test_sim_greedy.py`` checks the letters, buckets, storage and routes at every event of short runs. Here a
whole run is checked at every event for the cheaper laws, so that it takes a few seconds: the letter
balance, the storage books, and the greedy allocator's books of requests and bundles. Each letter a word
still misses is either an open request or the claim of a robot's delivery task, and each bundle in a letter
station's stock is either on offer or claimed by a robot's trip, except for the one transfer a station may
have in service, whose letter or bundle has already left the list it is counted in. The reference loses a
request or bundle at a failed pickup (``allocator.lose_request_on_failed_pickup``); these runs give them
back, so the books must balance exactly. At the end the stations' totals must account for every letter,
word and bundle, and the record's counts must fit inside them.
"""

from __future__ import annotations

from collections import Counter

import pytest

from ei_framework.api import DeliverLetter, FetchBundle
from ei_framework.sim.greedy_state import GreedyState
from ei_framework.sim.simulation import Simulation
from tests.sim.test_sim_conservation import InvariantChecker
from tests.sim.test_sim_greedy import greedy_spec


class BooksChecker:
    """The letter balance, the storage books and the allocator's request and bundle books."""

    def __init__(self) -> None:
        self.calls = 0
        self.busy_seen = 0  # events with a word station in service: the tolerance of 1 was exercised

    def __call__(self, sim: Simulation) -> None:
        self.calls += 1
        InvariantChecker.letters(sim)
        assert isinstance(sim.state, GreedyState)
        sim.state.storage.check()
        self.requests(sim)
        self.bundles(sim)
        self.busy_seen += any(s.busy for s in sim.warehouse.word_stations)

    @staticmethod
    def requests(sim: Simulation) -> None:
        # Per word station: open requests + delivery claims - letters its words miss is 0, or 1 while a
        # transfer is in service (its letter is in the word, its task still holds the request).
        listed = Counter(r.station for r in sim.warehouse.word_manager.open_requests)
        listed.update(t.request.station for t in sim.executor.tasks if isinstance(t, DeliverLetter))
        for station in sim.warehouse.word_stations:
            missing = sum(len(letters) for letters in station.missing_letters())
            excess = listed[station.index] - missing
            assert excess in ((0, 1) if station.busy else (0,)), (
                f"t={sim.fleet.time}: word station {station.index} misses {missing} letters, "
                f"{listed[station.index]} requested or claimed"
            )

    @staticmethod
    def bundles(sim: Simulation) -> None:
        listed = Counter(b.station for b in sim.warehouse.letter_manager.available)
        listed.update(t.bundle.station for t in sim.executor.tasks if isinstance(t, FetchBundle))
        for station in sim.warehouse.letter_stations:
            excess = listed[station.index] - station.n_bundles
            assert excess in ((0, 1) if station.busy else (0,)), (
                f"t={sim.fleet.time}: letter station {station.index} holds {station.n_bundles} bundles, "
                f"{listed[station.index]} offered or claimed"
            )


@pytest.mark.parametrize(
    ("robots", "flags"),
    [(10, ()), (10, ("world.no_interaction=true",))],
    ids=["10", "no-interaction-10"],
)
def test_a_whole_greedy_run_keeps_every_book(robots, flags):
    spec = greedy_spec(f"robots={robots}", "seed=5", "allocator.lose_request_on_failed_pickup=false", *flags)
    assert (spec.warmup_s, spec.duration_s) == (400.0, 600.0)
    sim = Simulation(spec)
    check = BooksChecker()
    summary = sim.run(observer=check)
    warehouse = sim.warehouse
    assert check.calls > 1000 and check.busy_seen > 0
    # Not vacuous: words were finished and bundles filled, after the warm-up too.
    assert (
        summary["words_completed"] > 0 and summary["letters_in_completed_words"] >= summary["words_completed"]
    )
    assert sum(s.bundles_delivered for s in warehouse.letter_stations) > 0
    # Since t = 0, every letter placed is in a finished word or in one still at a station.
    in_open_words = sum(
        len(letters) - len(missing)
        for station in warehouse.word_stations
        for letters, missing in zip(station.words, station.missing_letters(), strict=True)
    )
    assert warehouse.letters_placed == warehouse.letters_in_completed_words + in_open_words
    # Every word handed out is finished or still at its station; every bundle received is in a bucket, in
    # stock or in transit.
    assert warehouse.word_manager.words_assigned == warehouse.words_completed + sum(
        s.n_words for s in warehouse.word_stations
    )
    for station in warehouse.letter_stations:
        assert station.bundles_received == station.bundles_delivered + station.n_bundles + int(station.busy)
    # The record counts from the warm-up's end: its counts are at most the stations' totals since t = 0.
    assert 0 < summary["letters_placed"] <= warehouse.letters_placed
    assert summary["letters_in_completed_words"] <= warehouse.letters_in_completed_words
    assert sum(summary["letters_timeline"]) == summary["letters_placed"]
    if flags:
        assert summary["collisions"]["robot"] == summary["collisions"]["bucket"] == 0
