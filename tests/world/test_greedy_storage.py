"""The greedy world's storage books (docs/greedy-world.md 8.1, 8.5, 8.7): the closest free spot, a spot
freed at pickup, reservation of a named spot, and the invariants the reference relies on."""

from __future__ import annotations

import numpy as np
import pytest

from ei_framework.world.config import WorldConfig
from ei_framework.world.greedy_storage import GreedyStorage
from ei_framework.world.waypoint_layout import WaypointLayout

# Four spots: 0 at the origin, 1 and 2 equally far from (5, 5), 3 far off.
SPOTS = [(0.0, 0.0), (10.0, 0.0), (0.0, 10.0), (100.0, 100.0)]


def test_the_default_layout_starts_with_sixteen_free_spots():
    layout = WaypointLayout.from_config(WorldConfig())
    buckets = layout.initial_bucket_spots(68, np.random.default_rng(1))
    storage = GreedyStorage.from_layout(layout, buckets)
    assert (storage.n_spots, storage.n_buckets) == (84, 68)
    assert len(storage.free_spots()) == 16
    assert all(
        layout.positions[buckets[b]].tolist() == storage.position(storage.spot_of(b)).tolist()
        for b in range(68)
    )
    storage.check()


def test_a_bucket_waypoint_must_be_a_storage_spot():
    layout = WaypointLayout.from_config(WorldConfig())
    aisle = layout.grid_node(0, 0)
    with pytest.raises(ValueError, match=f"waypoint {aisle} is not a storage spot"):
        GreedyStorage.from_layout(layout, [aisle])


def test_two_buckets_cannot_start_on_one_spot():
    with pytest.raises(ValueError, match="two buckets start on one spot"):
        GreedyStorage(SPOTS, [1, 1])


@pytest.mark.parametrize(("point", "spot"), [((5.0, 5.0), 1), ((1.0, 9.0), 2), ((90.0, 90.0), 3)])
def test_the_closest_free_spot_is_by_straight_line_and_ties_go_to_spot_order(point, spot):
    # From (5, 5) spots 1 and 2 are both hypot(5, 5) away: the first in spot order wins.
    storage = GreedyStorage(SPOTS, [0])
    assert storage.free_spots() == [1, 2, 3]
    assert storage.closest_free(point) == spot


def test_stored_spots_lists_each_bucket_s_spot_in_the_order_asked_and_refuses_a_carried_bucket():
    storage = GreedyStorage(SPOTS, [3, 0, 2])
    assert storage.stored_spots([2, 0, 1]).tolist() == [2, 3, 0]
    storage.release(1)  # bucket 1 picked up
    with pytest.raises(ValueError, match="bucket 1 is not in storage"):
        storage.stored_spots([0, 1])
    storage.reserve(1, 1)  # sent to store at spot 1, not there yet
    with pytest.raises(ValueError, match="bucket 1 is not in storage"):
        storage.stored_spots([1])
    storage.set_down(1, 1)
    assert storage.stored_spots([1]).tolist() == [1]


def test_taken_spots_are_not_free_and_with_none_free_there_is_no_closest():
    storage = GreedyStorage(SPOTS, [0, 1, 2, 3])
    assert storage.free_spots() == [] and storage.closest_free((5.0, 5.0)) is None


def test_a_spot_is_free_the_moment_its_bucket_is_picked_up():
    storage = GreedyStorage(SPOTS, [0, 1])
    assert storage.stored_spot(0) == 0
    assert storage.release(0) == 0  # the pickup
    assert storage.spot_of(0) is None and storage.stored_spot(0) is None
    assert storage.free_spots() == [0, 2, 3]
    assert storage.closest_free((1.0, 1.0)) == 0  # another robot may store there at once
    storage.check()


def test_storing_reserves_a_named_spot_for_the_carried_bucket():
    storage = GreedyStorage(SPOTS, [0, 1])
    storage.release(0)
    storage.reserve(0, 3)  # not the closest: the allocator names it
    assert storage.spot_of(0) == 3 and storage.stored_spot(0) is None  # on its way
    assert storage.free_spots() == [0, 2]
    storage.set_down(0, 3)
    assert storage.stored_spot(0) == 3
    storage.check()


def test_the_books_refuse_what_the_reference_would_get_wrong():
    storage = GreedyStorage(SPOTS, [0, 1])
    storage.release(0)
    with pytest.raises(ValueError, match="spot 1 is not free"):
        storage.reserve(0, 1)
    # A bucket holding a reservation is not sent to a second spot (the reference would free a wrong entry).
    storage.reserve(0, 2)
    with pytest.raises(ValueError, match="bucket 0 already holds storage spot 2"):
        storage.reserve(0, 3)
    with pytest.raises(ValueError, match="set down at spot 3, but it was sent to 2"):
        storage.set_down(0, 3)
    storage.set_down(0, 2)
    with pytest.raises(ValueError, match="stands on it already"):
        storage.set_down(0, 2)
    storage.release(1)
    # Freeing a spot the bucket does not hold (the reference would put an empty entry into its free set).
    with pytest.raises(ValueError, match="bucket 1 holds no storage spot"):
        storage.release(1)
    storage.check()


def test_an_aborted_store_frees_its_reservation():
    storage = GreedyStorage(SPOTS, [0])
    storage.release(0)
    storage.reserve(0, 2)
    assert storage.release(0) == 2
    assert storage.free_spots() == [0, 1, 2, 3]


def test_the_books_stay_consistent_over_a_long_random_run():
    # Robots pick buckets up, carry them and store them at the closest free spot to a random point; at
    # every step at least n_spots - n_buckets spots are free, as section 8.5 needs.
    layout = WaypointLayout.from_config(WorldConfig())
    rng = np.random.default_rng(5)
    storage = GreedyStorage.from_layout(layout, layout.initial_bucket_spots(68, rng))
    carried: set[int] = set()
    travelling: set[int] = set()
    for _ in range(3000):
        bucket = int(rng.integers(68))
        if bucket in travelling:
            storage.set_down(bucket, storage.spot_of(bucket))
            travelling.remove(bucket)
        elif bucket in carried:
            spot = storage.closest_free(rng.uniform((0, 0), (200, 300)))
            storage.reserve(bucket, spot)
            carried.remove(bucket)
            travelling.add(bucket)
        else:
            storage.release(bucket)
            carried.add(bucket)
        storage.check()
        assert len(storage.free_spots()) == 16 + len(carried)
