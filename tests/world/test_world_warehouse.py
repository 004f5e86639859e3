import math

import numpy as np
import pytest

from ei_framework.world import WorldConfig, build_warehouse
from ei_framework.world.letters import N_LETTER_TYPES


def test_built_warehouse_is_the_reference_initial_state():
    w = build_warehouse(WorldConfig(), np.random.default_rng(0))
    assert w.initial_letters == 2828 == w.inventory.total_letters()
    assert w.storage.n_spots == 69 and w.storage.free_spots() == [68]
    # The managers have not run: the reference runs them after the robots' first task requests.
    assert [s.n_words for s in w.word_stations] == [0] * 7
    assert [s.n_bundles for s in w.letter_stations] == [0] * 3
    assert not w.word_manager.has_open_requests and not w.letter_manager.available
    assert len(w.backlog) == 10
    assert w.letter_balance() == (2828, 2828)
    w.settle()
    assert [s.n_words for s in w.word_stations] == [7] * 7
    assert [s.n_bundles for s in w.letter_stations] == [7] * 3
    assert len(w.backlog) == 10
    open_letters = sorted(r.letter for r in w.word_manager.open_requests)
    assert open_letters == sorted(letter for s in w.word_stations for word in s.words for letter in word)
    assert w.letter_balance() == (2828 + 21 * 4, 2828 + 21 * 4)
    assert w.bucket_positions.shape == (68, 2)


def test_same_seed_same_world():
    a = build_warehouse(WorldConfig(), np.random.default_rng(11))
    b = build_warehouse(WorldConfig(), np.random.default_rng(11))
    a.settle()
    b.settle()
    assert (a.inventory.counts == b.inventory.counts).all()
    assert a.backlog.words == b.backlog.words
    assert a.word_manager.open_requests == b.word_manager.open_requests
    assert a.letter_manager.available == b.letter_manager.available


@pytest.mark.parametrize("seed", range(4))
def test_letters_are_conserved_across_random_operations(seed):
    config = WorldConfig(release_robot_on_unservable_request=True)
    w = build_warehouse(config, np.random.default_rng(seed))
    w.settle()
    ops = np.random.default_rng(1000 + seed)
    busy: set[int] = set()  # buckets parked at a station; a bucket can be at one station only
    now = 0.0
    letter_transfers = bundle_transfers = started_word_services = 0
    for robot in range(3000):
        now += float(ops.exponential(0.8))
        free = [b for b in range(config.n_buckets) if b not in busy]
        if free and ops.random() < 0.75:
            station = w.word_stations[int(ops.integers(len(w.word_stations)))]
            needed = [letter for missing in station.missing_letters() for letter in missing]
            bucket = int(ops.choice(free))
            letter = int(ops.integers(N_LETTER_TYPES))
            if needed and ops.random() < 0.9:
                letter = int(ops.choice(needed))
                holders = [b for b in w.inventory.buckets_holding(letter) if b not in busy]
                if holders:
                    bucket = int(ops.choice(holders))
            xy = station.xy + (ops.normal(0, 3, 2) if ops.random() < 0.2 else 0)
            station.request(robot, bucket, letter, xy, now)
            busy.add(bucket)
        elif free:
            station = w.letter_stations[int(ops.integers(len(w.letter_stations)))]
            stock = station.bundles
            letter = (
                int(ops.choice(stock)) if stock and ops.random() < 0.9 else int(ops.integers(N_LETTER_TYPES))
            )
            bucket = int(ops.choice(free))
            station.request(robot, bucket, letter, station.xy, now)
            busy.add(bucket)
        for station in [*w.word_stations, *w.letter_stations]:
            for transfer in station.advance(now):
                busy.discard(transfer.bucket)
                if transfer.delivered and station in w.word_stations:
                    letter_transfers += 1
                elif transfer.delivered:
                    bundle_transfers += 1
        w.settle()
        present, created = w.letter_balance()
        assert present == created
        loads = w.inventory.counts.sum(axis=1)
        assert loads.max() <= config.bucket_capacity and w.inventory.counts.min() >= 0
        # A letter counts from its transfer's start: the finished transfers plus those in service.
        started_word_services = letter_transfers + sum(s.busy for s in w.word_stations)
        assert w.letters_placed == started_word_services
    # Flush every transfer in progress, then check against a ledger kept independently of the world.
    for station in [*w.word_stations, *w.letter_stations]:
        for transfer in station.advance(math.inf):
            if transfer.delivered and station in w.word_stations:
                letter_transfers += 1
            elif transfer.delivered:
                bundle_transfers += 1
    assert letter_transfers >= started_word_services > 300
    assert bundle_transfers > 100
    assert w.letters_placed == letter_transfers
    assert w.inventory.total_letters() == 2828 - letter_transfers + 4 * bundle_transfers
    stock = sum(s.n_bundles for s in w.letter_stations)
    received = sum(s.bundles_received for s in w.letter_stations)
    assert received == bundle_transfers + stock  # each bundle received is delivered or still in stock
    assert w.words_completed > 0
    assert sum(s.dropped_requests for s in [*w.word_stations, *w.letter_stations]) > 0
