import numpy as np
import pytest

from ei_framework.world.config import WorldConfig
from ei_framework.world.dictionary import load_dictionary, parse_words
from ei_framework.world.inventory import Inventory, initial_bundle_count, initial_inventory
from ei_framework.world.letters import encode


def test_initial_bundle_count_rounds_half_up():
    # 0.8 * 68 * 52 / 4 = 707.2 -> 707
    assert initial_bundle_count(WorldConfig()) == 707
    # 0.5 * 3 * 5 / 2 = 3.75 -> 4 ; 0.5 * 1 * 5 / 4 = 0.625 -> 1 ; 0.1 * 1 * 5 / 4 = 0.125 -> 0
    assert (
        initial_bundle_count(
            WorldConfig(n_buckets=3, bucket_capacity=5, bundle_size=2, initial_inventory=0.5)
        )
        == 4
    )
    assert initial_bundle_count(WorldConfig(n_buckets=1, bucket_capacity=5, initial_inventory=0.5)) == 1
    assert initial_bundle_count(WorldConfig(n_buckets=1, bucket_capacity=5, initial_inventory=0.1)) == 0


def test_initial_inventory_is_707_bundles_within_capacity():
    inv = initial_inventory(WorldConfig(), load_dictionary(), np.random.default_rng(0))
    assert inv.total_letters() == 2828
    counts = inv.counts
    assert counts.shape == (68, 416)
    assert (counts % 4 == 0).all()  # whole bundles of identical letters only
    assert counts.sum(axis=1).max() <= 52
    assert counts.sum() // 4 == 707


def test_initial_inventory_spreads_uniformly_over_buckets_with_room():
    fulls = []
    for seed in range(20):
        inv = initial_inventory(WorldConfig(), load_dictionary(), np.random.default_rng(seed))
        loads = np.array([inv.load(b) for b in range(68)])
        fulls.append(int((loads == 52).sum()))
    # The reference reports about 20 full buckets; 707 of 884 bundle slots are filled.
    assert 14 <= np.mean(fulls) <= 26


def test_initial_inventory_characters_follow_the_dictionary():
    d = parse_words(b"ab\n")  # half a, half b
    inv = initial_inventory(WorldConfig(), d, np.random.default_rng(1))
    per_char = inv.counts.reshape(68, 26, 16).sum(axis=(0, 2))
    assert per_char[2:].sum() == 0
    assert abs(per_char[0] / 2828 - 0.5) < 0.05


def test_initial_inventory_is_deterministic():
    a = initial_inventory(WorldConfig(), load_dictionary(), np.random.default_rng(42)).counts
    b = initial_inventory(WorldConfig(), load_dictionary(), np.random.default_rng(42)).counts
    c = initial_inventory(WorldConfig(), load_dictionary(), np.random.default_rng(43)).counts
    assert (a == b).all()
    assert (a != c).any()


def test_add_and_remove_check_capacity_and_presence():
    inv = Inventory(2, capacity=8)
    e3 = encode("e", 3)
    inv.add(0, e3, 4)
    inv.add(0, e3, 4)
    assert (inv.count(0, e3), inv.load(0), inv.room(0)) == (8, 8, 0)
    with pytest.raises(ValueError, match="room"):
        inv.add(0, e3, 4)
    assert not inv.has(1, e3)
    with pytest.raises(ValueError, match="holds no e3"):
        inv.remove(1, e3)
    inv.remove(0, e3)
    assert (inv.count(0, e3), inv.total_letters()) == (7, 7)
    assert list(inv.buckets_holding(e3)) == [0]
    assert inv.letters_in(0) == [e3]
    assert not inv.counts.flags.writeable


def test_add_bundles_adds_every_pair_or_nothing():
    inv = Inventory(3, capacity=8)
    e3, a0 = encode("e", 3), encode("a", 0)
    inv.add_bundles([0, 2, 0], [e3, a0, a0], 4)
    assert (inv.count(0, e3), inv.count(0, a0), inv.count(2, a0), inv.load(0), inv.load(1)) == (4, 4, 4, 8, 0)
    # Bucket 2 holds 4; two more bundles of 4 overflow it, so neither is added, nor the one for bucket 1.
    with pytest.raises(ValueError, match="bucket 2 has room for 4 letters, not 8"):
        inv.add_bundles([1, 2, 2], [e3, e3, e3], 4)
    assert (inv.load(1), inv.load(2), inv.total_letters()) == (0, 4, 12)
    with pytest.raises(ValueError, match="must pair up"):
        inv.add_bundles([1], [e3, a0], 4)
    with pytest.raises(ValueError, match="n_letters=0"):
        inv.add_bundles([1], [e3], 0)
