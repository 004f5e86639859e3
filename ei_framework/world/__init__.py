"""The Alphabet Soup warehouse: layout, inventory, stations and order managers, as pure event-time logic.

Motion belongs to the kernel; everything here is called at event times by the simulation loop.
"""

from ei_framework.world.config import WorldConfig
from ei_framework.world.dictionary import Dictionary, load_dictionary
from ei_framework.world.inventory import Inventory, initial_bundle_count, initial_inventory
from ei_framework.world.layout import StorageSpots, initial_robot_positions, scaled, storage_grid
from ei_framework.world.orders import (
    AvailableBundle,
    LetterManager,
    OpenRequest,
    Word,
    WordBacklog,
    WordOrderManager,
    settle,
)
from ei_framework.world.stations import DropReason, LetterStation, Transfer, WordStation
from ei_framework.world.storage_grid import StorageGrid
from ei_framework.world.warehouse import Warehouse, build_warehouse
from ei_framework.world.waypoint_layout import WaypointKind, WaypointLayout

__all__ = [
    "AvailableBundle",
    "Dictionary",
    "DropReason",
    "Inventory",
    "LetterManager",
    "LetterStation",
    "OpenRequest",
    "StorageGrid",
    "StorageSpots",
    "Transfer",
    "Warehouse",
    "WaypointKind",
    "WaypointLayout",
    "Word",
    "WordBacklog",
    "WordOrderManager",
    "WordStation",
    "WorldConfig",
    "build_warehouse",
    "initial_bundle_count",
    "initial_inventory",
    "initial_robot_positions",
    "load_dictionary",
    "scaled",
    "settle",
    "storage_grid",
]
