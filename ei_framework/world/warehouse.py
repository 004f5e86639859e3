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
from ei_framework.world.greedy_storage import GreedyStorage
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
from ei_framework.world.waypoint_layout import WaypointLayout


@dataclass
class Warehouse:
    """Everything of the world except the robots.

    Attributes:
        config: The validated world parameters.
        inventory: Letters per bucket.
        bucket_positions: Initial bucket centres, map units, shape (n_buckets, 2); motion is the kernel's.
        storage: Storage spots: the simple world's grid cells and their free FIFO, or the greedy world's
            waypoint spots and their books.
        word_stations: Pick stations, by index.
        letter_stations: Replenishment stations, by index.
        backlog: Waiting words.
        word_manager: Assigns words, holds open letter requests.
        letter_manager: Orders bundles, holds available bundles.
        initial_letters: Letters in the buckets at start, for the conservation ledger.
        waypoints: The greedy world's waypoint layout; None in the simple world.
    """

    config: WorldConfig
    inventory: Inventory
    bucket_positions: npt.NDArray[np.float64]
    storage: StorageSpots | GreedyStorage
    word_stations: list[WordStation]
    letter_stations: list[LetterStation]
    backlog: WordBacklog
    word_manager: WordOrderManager
    letter_manager: LetterManager
    initial_letters: int
    waypoints: WaypointLayout | None = None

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

    @property
    def letters_in_completed_words(self) -> int:
        """Letters of the words finished so far, counted when each word finishes."""
        return sum(station.letters_in_completed_words for station in self.word_stations)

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
    return _assemble(
        config,
        rng,
        dictionary,
        word_station_positions(config),
        letter_station_positions(config),
        initial_bucket_positions(config),
        StorageSpots(config),
    )


def build_greedy_warehouse(
    config: WorldConfig,
    rng: np.random.Generator,
    spot_rng: np.random.Generator,
    dictionary: Dictionary | None = None,
) -> Warehouse:
    """The greedy world's warehouse (``docs/greedy-world.md`` sections 2 and 8.1), as :func:`build_warehouse`.

    Its buckets stand on storage spots of the waypoint layout, drawn from ``spot_rng`` (section 2.7: the
    reference's are in a hash order that no seed reproduces), and its stations sit at the layout's station
    centres. ``rng`` makes the same draws as in the simple world: stock, then backlog.

    Raises:
        ValueError: The config is invalid or has no routable waypoint layout.
    """
    config.validate()
    layout = WaypointLayout.from_config(config)
    bucket_waypoints = layout.initial_bucket_spots(config.n_buckets, spot_rng)
    warehouse = _assemble(
        config,
        rng,
        dictionary,
        layout.positions[layout.word_queues[:, 1]],
        layout.positions[layout.letter_queues[:, 1]],
        np.array(layout.positions[bucket_waypoints]),
        GreedyStorage.from_layout(layout, bucket_waypoints),
    )
    warehouse.waypoints = layout
    return warehouse


def _assemble(
    config: WorldConfig,
    rng: np.random.Generator,
    dictionary: Dictionary | None,
    word_xy: npt.NDArray[np.float64],
    letter_xy: npt.NDArray[np.float64],
    bucket_xy: npt.NDArray[np.float64],
    storage: StorageSpots | GreedyStorage,
) -> Warehouse:
    """Stock, stations, backlog and managers around given positions and storage (the draws of ``rng``)."""
    words = load_dictionary() if dictionary is None else dictionary
    inventory = initial_inventory(config, words, rng)
    word_stations = [WordStation(i, xy, config, inventory) for i, xy in enumerate(word_xy)]
    letter_stations = [LetterStation(i, xy, config, inventory) for i, xy in enumerate(letter_xy)]
    backlog = WordBacklog(words, colour_law(config), config.number_of_words, rng)
    letter_manager = LetterManager(letter_stations, config.bundle_size, rng)
    word_manager = WordOrderManager(backlog, word_stations, letter_manager, rng)
    return Warehouse(
        config,
        inventory,
        bucket_xy,
        storage,
        word_stations,
        letter_stations,
        backlog,
        word_manager,
        letter_manager,
        inventory.total_letters(),
    )
