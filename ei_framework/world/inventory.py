"""What every bucket holds: letter counts per bucket, with capacity and presence checks.

Counts live in one (n_buckets, 416) integer array so that totals for conservation checks and "which
buckets hold this letter" queries are single numpy reductions instead of loops over buckets.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from ei_framework.world.config import WorldConfig
from ei_framework.world.dictionary import Dictionary
from ei_framework.world.letters import N_LETTER_TYPES, Letter, bundle_letter, colour_law, format_letter


class Inventory:
    """Letter counts of all buckets."""

    def __init__(self, n_buckets: int, capacity: int) -> None:
        if n_buckets < 1 or capacity < 1:
            raise ValueError(f"n_buckets={n_buckets}, capacity={capacity} is invalid: both must be >= 1")
        self._counts = np.zeros((n_buckets, N_LETTER_TYPES), dtype=np.int64)
        self._totals = np.zeros(n_buckets, dtype=np.int64)
        self.capacity = capacity

    @property
    def n_buckets(self) -> int:
        """Buckets in the warehouse."""
        return self._totals.size

    @property
    def counts(self) -> npt.NDArray[np.int64]:
        """Read-only view of the counts, shape (n_buckets, 416), indexed [bucket, letter]."""
        view = self._counts.view()
        view.flags.writeable = False
        return view

    def count(self, bucket: int, letter: Letter) -> int:
        """Copies of a letter in a bucket."""
        return int(self._counts[bucket, letter])

    def has(self, bucket: int, letter: Letter) -> bool:
        """Whether a bucket holds at least one copy of a letter."""
        return bool(self._counts[bucket, letter] > 0)

    def load(self, bucket: int) -> int:
        """Letters in a bucket."""
        return int(self._totals[bucket])

    def room(self, bucket: int) -> int:
        """Letters a bucket can still take."""
        return self.capacity - int(self._totals[bucket])

    def has_room_for(self, bucket: int, n_letters: int) -> bool:
        """Whether a bucket can take ``n_letters`` more letters (a bundle needs room for all of them)."""
        return self.room(bucket) >= n_letters

    def letters_in(self, bucket: int) -> list[Letter]:
        """Distinct letters present in a bucket, in ascending code order."""
        # nonzero() on the 1-D row skips flatnonzero's ravel wrapper; the simple allocator calls this once
        # per bucket it considers.
        return self._counts[bucket].nonzero()[0].tolist()

    def buckets_holding(self, letter: Letter) -> npt.NDArray[np.int64]:
        """Buckets holding at least one copy of a letter, in bucket-array order."""
        return np.flatnonzero(self._counts[:, letter])

    def total_letters(self) -> int:
        """Letters in all buckets together; the bucket term of the conservation law."""
        return int(self._totals.sum())

    def add(self, bucket: int, letter: Letter, n_letters: int) -> None:
        """Put ``n_letters`` copies of a letter into a bucket (a bundle, from a letter station).

        Raises:
            ValueError: The bucket has no room for all of them, or n_letters < 1.
        """
        if n_letters < 1:
            raise ValueError(f"n_letters={n_letters} is invalid: must be >= 1")
        if not self.has_room_for(bucket, n_letters):
            raise ValueError(
                f"bucket {bucket} has room for {self.room(bucket)} letters, not {n_letters} "
                f"of {format_letter(letter)}"
            )
        self._counts[bucket, letter] += n_letters
        self._totals[bucket] += n_letters

    def add_bundles(self, buckets: list[int], letters: list[Letter], n_letters: int) -> None:
        """Put ``n_letters`` copies of ``letters[i]`` into ``buckets[i]`` for every i, all or none.

        Raises:
            ValueError: A bucket would overflow, the lists differ in length, or n_letters < 1.
        """
        if n_letters < 1:
            raise ValueError(f"n_letters={n_letters} is invalid: must be >= 1")
        if len(buckets) != len(letters):
            raise ValueError(f"{len(buckets)} buckets for {len(letters)} letters: the lists must pair up")
        index = np.asarray(buckets, dtype=np.int64)
        added = np.bincount(index, minlength=self.n_buckets) * n_letters
        over = np.flatnonzero(self._totals + added > self.capacity)
        if over.size:
            bucket = int(over[0])
            raise ValueError(
                f"bucket {bucket} has room for {self.room(bucket)} letters, not {int(added[bucket])}"
            )
        np.add.at(self._counts, (index, np.asarray(letters, dtype=np.int64)), n_letters)
        self._totals += added

    def remove(self, bucket: int, letter: Letter) -> None:
        """Take one copy of a letter out of a bucket (to a word station).

        Raises:
            ValueError: The bucket holds no copy of the letter.
        """
        if self._counts[bucket, letter] <= 0:
            raise ValueError(f"bucket {bucket} holds no {format_letter(letter)}")
        self._counts[bucket, letter] -= 1
        self._totals[bucket] -= 1


def initial_bundle_count(config: WorldConfig) -> int:
    """Bundles of the initial inventory: the reference rounds a fraction of the capacity half up (707)."""
    capacity_in_bundles = config.n_buckets * config.bucket_capacity / config.bundle_size
    return int(np.floor(config.initial_inventory * capacity_in_bundles + 0.5))


def initial_inventory(config: WorldConfig, dictionary: Dictionary, rng: np.random.Generator) -> Inventory:
    """Fill the buckets with the reference's initial stock.

    Each bundle gets its character from the dictionary's character frequencies and its colour from the
    colour law, and goes into a bucket drawn uniformly from those that still have room for a whole
    bundle. If the rounded bundle count exceeds what the buckets can take (possible only for an
    initial_inventory near 1 with a capacity that is not a multiple of the bundle size), the surplus
    bundles are not placed.
    """
    inventory = Inventory(config.n_buckets, config.bucket_capacity)
    characters = dictionary.character_law()
    colours = colour_law(config)
    bundle = config.bundle_size
    # Loads are kept in a Python list and the counts filled in one numpy call at the end: the draws must
    # come one at a time, in the reference's order, but per-bundle numpy indexing cost more than they do.
    loads = [0] * config.n_buckets
    placed_buckets: list[int] = []
    placed_letters: list[int] = []
    with_room = list(range(config.n_buckets))
    for _ in range(initial_bundle_count(config)):
        if not with_room:
            break
        letter = bundle_letter(characters, colours, rng)
        slot = int(rng.integers(len(with_room)))
        bucket = with_room[slot]
        placed_buckets.append(bucket)
        placed_letters.append(letter)
        loads[bucket] += bundle
        if config.bucket_capacity - loads[bucket] < bundle:
            # Swap-remove keeps the draw uniform over the remaining buckets at O(1) cost.
            with_room[slot] = with_room[-1]
            with_room.pop()
    inventory.add_bundles(placed_buckets, placed_letters, bundle)
    return inventory
