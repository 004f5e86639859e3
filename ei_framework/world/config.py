"""The world parameters of the reference Alphabet Soup warehouse, in one validated, immutable record.

Lengths are abstract map units, times are seconds, speeds map units per second. The defaults are those of
the reference simulator's default configuration, so ``WorldConfig()`` is the paper's world. Each known
quirk of the reference is a boolean switch whose default reproduces the reference; setting it to the
other value gives the clean behaviour.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass, fields
from typing import Any

from ei_framework.world.storage_grid import StorageGrid

# Zipf-like 1/k law over 16 colours as printed in the reference configuration. It sums to 1.001, not 1:
# the reference keeps the rounded values, and so do we (see ``normalise_colour_probabilities``).
REFERENCE_COLOUR_PROBABILITIES: tuple[float, ...] = (
    0.296, 0.148, 0.099, 0.074, 0.059, 0.049, 0.042, 0.037,
    0.033, 0.030, 0.027, 0.025, 0.023, 0.021, 0.020, 0.018,
)  # fmt: skip

MAX_COLOURS = 16
"""Colours a letter can have; the letter code reserves 4 bits for the colour."""

COLOUR_SUM_TOLERANCE = 0.01
"""How far the colour probabilities may sum away from 1 (the reference's own table is 0.001 off)."""

STRUCTURAL_LIMITS: dict[str, int] = {
    "n_letter_stations": 1_000,
    "n_word_stations": 1_000,
    "number_of_words": 10_000,
    "word_station_capacity": 1_000,
    "letter_station_capacity": 1_000,
}
"""Largest counts a world is built with. World building makes every station, every backlog word and every
word a station holds one Python object at a time, and stations scan their words per letter: a billion would
spin for hours before the first step (10 000 word stations, or a word station capacity of 10 000, took
minutes for a 5-s run here; 1 000 took seconds). The limits are over a hundred times the reference's values
and leave room for ``layout.scaled`` worlds (1 000 robots: 350 word stations)."""

LAYOUTS = ("storage_grid", "waypoints")
"""The two worlds of the reference: the simple example's free-space storage grid, and the greedy world's
waypoint graph (``docs/greedy-world.md``), whose robots route from waypoint to waypoint."""

MAX_STORAGE_LETTERS = 1_000_000
"""Largest ``n_buckets * bucket_capacity``: the initial stock is placed one bundle at a time (10^6 letters
took 6 s here, 10^7 over a minute); the reference has 3 536."""


@dataclass(frozen=True)
class WorldConfig:
    """Every world default of the reference simulator.

    Attributes:
        map_width: Extent of the map along x, map units.
        map_height: Extent of the map along y, map units.
        robot_radius: Robot disc radius, map units (the reference's ``bucketbot_size`` is a radius).
        bucket_radius: Bucket disc radius, map units.
        station_radius: Station disc radius, map units; also the service reach of a station and the
            distance of the station centres from the left and right map edges.
        tolerance: Pickup reach, map units; arrival threshold is a third of it.
        n_letter_stations: Replenishment stations on the left edge.
        n_word_stations: Pick stations on the right edge.
        n_buckets: Movable shelves.
        bucket_capacity: Letters a bucket holds at most.
        bundle_size: Identical letters in one bundle.
        initial_inventory: Fraction of the total bucket capacity filled at start, in [0, 1].
        number_of_words: Size of the backlog of words waiting for a word station.
        word_station_capacity: Words a word station works on at once.
        letter_station_capacity: Bundles a letter station holds at once.
        bucket_to_letter_time: Seconds a word station and the serving robot are blocked per letter.
        word_completion_time: Seconds a word station is blocked after it completes a word.
        letter_to_bucket_time: Seconds a letter station and the serving robot are blocked per bundle.
        bucket_pickup_setdown_time: Seconds a robot is blocked to pick up or set down a bucket.
        collision_penalty_time: Seconds a robot is frozen after a rejected move.
        max_velocity: Top robot speed, map units per second.
        max_acceleration: Largest change of robot velocity, map units per second squared.
        colour_probabilities: Probability of each colour id 0, 1, ... for letters of words and bundles.
        storage_registers_one_empty_cell: Reference bug: of the storage cells left empty by the initial
            placement, only the first is registered as a free spot. False registers all of them.
        normalise_colour_probabilities: False draws colours from the cumulative table as given (the
            reference; the last colour absorbs any shortfall or excess of the sum). True rescales the
            table to sum to exactly 1 first.
        release_robot_on_unservable_request: False reproduces the reference, which silently drops a
            request a station cannot serve and leaves the robot waiting forever. True reports the drop as
            an undelivered transfer so that the robot can be released.
        gothru: Robots neither block nor perceive each other (paper section 4.4, *GoThru*); carried
            buckets still collide with other buckets.
        no_interaction: Nothing interacts: robots and buckets pass through each other; only the map
            edges still bound the robots.
        layout: ``storage_grid``, the simple example's world (buckets in a grid, robots drive freely), or
            ``waypoints``, the greedy world's (buckets on the spots of a waypoint graph, robots route along
            its one-way aisles; ``docs/greedy-world.md``).
    """

    map_width: float = 200.0
    map_height: float = 300.0
    robot_radius: float = 4.0
    bucket_radius: float = 4.0
    station_radius: float = 5.0
    tolerance: float = 2.5
    n_letter_stations: int = 3
    n_word_stations: int = 7
    n_buckets: int = 68
    bucket_capacity: int = 52
    bundle_size: int = 4
    initial_inventory: float = 0.8
    number_of_words: int = 10
    word_station_capacity: int = 7
    letter_station_capacity: int = 7
    bucket_to_letter_time: float = 2.0
    word_completion_time: float = 5.0
    letter_to_bucket_time: float = 3.0
    bucket_pickup_setdown_time: float = 0.5
    collision_penalty_time: float = 0.5
    max_velocity: float = 50.0
    max_acceleration: float = 100.0
    colour_probabilities: tuple[float, ...] = REFERENCE_COLOUR_PROBABILITIES
    storage_registers_one_empty_cell: bool = True
    normalise_colour_probabilities: bool = False
    release_robot_on_unservable_request: bool = False
    gothru: bool = False
    no_interaction: bool = False
    layout: str = "storage_grid"

    @classmethod
    def from_mapping(cls, values: Mapping[str, Any]) -> WorldConfig:
        """Build from a plain mapping (YAML, Hydra) so that a misspelt key fails instead of being ignored.

        Raises:
            ValueError: A key is not a ``WorldConfig`` field, or the result fails :meth:`validate`.
        """
        known = {f.name for f in fields(cls)}
        for key in values:
            if key not in known:
                raise ValueError(f"{key}: unknown world key; allowed keys are {sorted(known)}")
        kwargs = dict(values)
        # YAML writes 5 for 5.0: a whole number where a float is declared is that float (the kernel takes
        # float64 arrays), while a bool, which Python counts as an int, is left for validate to refuse.
        for field in fields(cls):
            value = kwargs.get(field.name)
            if field.type in ("float", float) and isinstance(value, int) and not isinstance(value, bool):
                kwargs[field.name] = float(value)
        if "colour_probabilities" in kwargs:
            kwargs["colour_probabilities"] = tuple(float(p) for p in kwargs["colour_probabilities"])
        config = cls(**kwargs)
        config.validate()
        return config

    def replace(self, **changes: Any) -> WorldConfig:
        """Return a copy with some fields changed; the copy is not validated until asked."""
        return dataclasses.replace(self, **changes)

    def validate(self) -> WorldConfig:
        """Reject values no world can have, naming the key and its allowed range.

        Returns:
            self, so that construction and validation chain.

        Raises:
            ValueError: The first impossible value found.
        """
        # A string such as "no" is truthy: taken as given it would switch a quirk or GoThru on.
        for field in fields(self):
            if field.type in ("bool", bool):
                value = getattr(self, field.name)
                _require(isinstance(value, bool), field.name, value, "true or false")
        for key in (
            "map_width",
            "map_height",
            "robot_radius",
            "bucket_radius",
            "station_radius",
            "tolerance",
            "max_velocity",
            "max_acceleration",
        ):
            _require(
                _finite(getattr(self, key)) and getattr(self, key) > 0,
                key,
                getattr(self, key),
                "a finite number > 0",
            )
        for key in (
            "bucket_to_letter_time",
            "word_completion_time",
            "letter_to_bucket_time",
            "bucket_pickup_setdown_time",
            "collision_penalty_time",
        ):
            _require(
                _finite(getattr(self, key)) and getattr(self, key) >= 0,
                key,
                getattr(self, key),
                "a finite time >= 0 s",
            )
        for key in (
            "n_letter_stations",
            "n_word_stations",
            "n_buckets",
            "bundle_size",
            "number_of_words",
            "word_station_capacity",
            "letter_station_capacity",
        ):
            _require(
                _is_int(getattr(self, key)) and getattr(self, key) >= 1,
                key,
                getattr(self, key),
                "an integer >= 1",
            )
        _require(
            _is_int(self.bucket_capacity) and self.bucket_capacity >= self.bundle_size,
            "bucket_capacity",
            self.bucket_capacity,
            f"an integer >= bundle_size ({self.bundle_size})",
        )
        for key, limit in STRUCTURAL_LIMITS.items():
            value = getattr(self, key)
            _require(value <= limit, key, value, f"<= {limit:,} (a structural limit)")
        _require(
            self.n_buckets * self.bucket_capacity <= MAX_STORAGE_LETTERS,
            "bucket_capacity",
            self.bucket_capacity,
            f"at most {MAX_STORAGE_LETTERS:,} letters of storage in all, n_buckets ({self.n_buckets}) x "
            "bucket_capacity (a structural limit)",
        )
        _require(
            _finite(self.initial_inventory) and 0.0 <= self.initial_inventory <= 1.0,
            "initial_inventory",
            self.initial_inventory,
            "a fraction in [0, 1]",
        )
        _require(self.layout in LAYOUTS, "layout", self.layout, f"one of {', '.join(LAYOUTS)}")
        self._validate_colours()
        self._validate_geometry()
        return self

    def _validate_colours(self) -> None:
        probabilities = self.colour_probabilities
        _require(
            1 <= len(probabilities) <= MAX_COLOURS,
            "colour_probabilities",
            probabilities,
            f"1 to {MAX_COLOURS} probabilities",
        )
        _require(
            all(_finite(p) and p >= 0 for p in probabilities),
            "colour_probabilities",
            probabilities,
            "probabilities >= 0",
        )
        _require(
            abs(math.fsum(probabilities) - 1.0) <= COLOUR_SUM_TOLERANCE,
            "colour_probabilities",
            probabilities,
            f"probabilities summing to 1 +/- {COLOUR_SUM_TOLERANCE}",
        )

    def _validate_geometry(self) -> None:
        # Stations may overlap one another: they are not obstacles, so nothing physical forbids it (and
        # ``layout.scaled`` produces it for large factors).
        _require(
            self.station_radius * 2 < self.map_width,
            "station_radius",
            self.station_radius,
            f"< map_width / 2 ({self.map_width / 2})",
        )
        grid = StorageGrid.fit(
            self.map_width, self.map_height, self.station_radius, self.bucket_radius, self.n_buckets
        )
        _require(
            grid.usable_width > 0 and grid.usable_height > 0,
            "map_width",
            (self.map_width, self.map_height),
            "large enough to leave a storage area after the station and bucket margins",
        )
        diameter = 2 * self.bucket_radius
        _require(
            grid.cell_width >= diameter and grid.cell_height >= diameter,
            "n_buckets",
            self.n_buckets,
            f"few enough for a storage cell to hold a bucket (cells {grid.cell_width:.3g} x "
            f"{grid.cell_height:.3g} < bucket diameter {diameter})",
        )


def _require(condition: bool, key: str, value: object, allowed: str) -> None:
    if not condition:
        raise ValueError(f"{key}={value!r} is invalid: must be {allowed}")


def _finite(value: object) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)


def _is_int(value: object) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)
