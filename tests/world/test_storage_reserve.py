from ei_framework.world.config import WorldConfig
from ei_framework.world.layout import StorageSpots


def test_reserve_takes_a_spot_from_the_middle_of_the_fifo_and_keeps_the_others_in_order():
    spots = StorageSpots(WorldConfig())
    for bucket in (5, 9, 2):
        spots.release(bucket)
    assert spots.free_spots() == [68, 5, 9, 2]
    assert spots.reserve(9)
    assert spots.free_spots() == [68, 5, 2]
    spots.store(9, 9)  # bucket 9 comes back to its own cell, which is reserved for it now
    assert spots.spot_of(9) == 9


def test_reserve_refuses_a_spot_that_is_not_free_and_changes_nothing():
    spots = StorageSpots(WorldConfig())
    assert not spots.reserve(3)  # held by bucket 3
    assert spots.free_spots() == [68]
    assert spots.reserve(68)
    assert not spots.reserve(68)  # already taken
    assert spots.free_spots() == []
