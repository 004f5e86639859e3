"""Assembly of one Alphabet Soup warehouse from a config, and its letter-conservation ledger.

The simulation loop needs every world object wired to the same inventory and random generator; building
them in one place keeps the wiring (and the order of random draws, hence determinism) in one place too.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ei_framework.world.config import WorldConfig
from ei_framework.world.dictionary import Dictionary, load_dictionary
from ei_framework.world.inventory import Inventory, initial_inventory
from ei_framework.world.layout import (
    StorageSpots,
    initial_bucket_positions,
    letter_station_positions,
    word_station_positions,
)
from ei_framework.world.letters import colour_law
from ei_framework.world.orders import LetterManager, WordBacklog, WordOrderManager, settle
from ei_framework.world.stations import LetterStation, WordStation


@dataclass
class Warehouse:
    """Everything of the world except the robots.

    Attributes:
        config: The validated world parameters.
        inventory: Letters per bucket.
        bucket_positions: Initial bucket centres, map units, shape (n_buckets, 2); motion is the kernel's.
        storage: Storage spots and their free FIFO.
        word_stations: Pick stations, by index.
        letter_stations: Replenishment stations, by index.
        backlog: Waiting words.
        word_manager: Assigns words, holds open letter requests.
        letter_manager: Orders bundles, holds available bundles.
        initial_letters: Letters in the buckets at start, for the conservation ledger.
    """

    config: WorldConfig
    inventory: Inventory
    bucket_positions: npt.NDArray[np.float64]
    storage: StorageSpots
    word_stations: list[WordStation]
    letter_stations: list[LetterStation]
    backlog: WordBacklog
    word_manager: WordOrderManager
    letter_manager: LetterManager
    initial_letters: int

    def settle(self) -> int:
        """Let the managers react to a state change (see :func:`ei_framework.world.orders.settle`)."""
        return settle(self.word_manager, self.letter_manager)

    @property
    def letters_placed(self) -> int:
        """Letters moved from buckets into words so far, each from its transfer's start (the paper's Y)."""
        return sum(station.letters_placed for station in self.word_stations)

    @property
    def words_completed(self) -> int:
        """Words finished so far."""
        return sum(station.words_completed for station in self.word_stations)

    def letter_balance(self) -> tuple[int, int]:
        """Both sides of the conservation law: (letters present or consumed, letters ever created).

        Present or consumed = in buckets + at letter stations (stock and in transit) + placed into words;
        created = initial stock + bundle_size * bundles received.
        """
        present = (
            self.inventory.total_letters()
            + sum(station.letters_held for station in self.letter_stations)
            + self.letters_placed
        )
        bundles = sum(station.bundles_received for station in self.letter_stations)
        return present, self.initial_letters + self.config.bundle_size * bundles


def build_warehouse(
    config: WorldConfig, rng: np.random.Generator, dictionary: Dictionary | None = None
) -> Warehouse:
    """Build a warehouse in its initial state: buckets stocked, the backlog drawn, stations still empty.

    The managers have not run yet: in the reference they first run after the robots in the first step, so
    the robots' first task requests find no word and no bundle. Call :meth:`Warehouse.settle` to run them.
    """
    config.validate()
    words = load_dictionary() if dictionary is None else dictionary
    inventory = initial_inventory(config, words, rng)
    word_stations = [
        WordStation(i, xy, config, inventory) for i, xy in enumerate(word_station_positions(config))
    ]
    letter_stations = [
        LetterStation(i, xy, config, inventory) for i, xy in enumerate(letter_station_positions(config))
    ]
    backlog = WordBacklog(words, colour_law(config), config.number_of_words, rng)
    letter_manager = LetterManager(letter_stations, config.bundle_size, rng)
    word_manager = WordOrderManager(backlog, word_stations, letter_manager, rng)
    return Warehouse(
        config,
        inventory,
        initial_bucket_positions(config),
        StorageSpots(config),
        word_stations,
        letter_stations,
        backlog,
        word_manager,
        letter_manager,
        inventory.total_letters(),
    )
