import math
from dataclasses import fields
from pathlib import Path

import pytest
import yaml

from ei_framework.world.config import WorldConfig

YAML_PATH = Path(__file__).resolve().parents[2] / "conf" / "world" / "alphabet_soup.yaml"


def test_defaults_are_the_reference_world():
    c = WorldConfig()
    assert (c.map_width, c.map_height) == (200, 300)
    assert (c.robot_radius, c.bucket_radius, c.station_radius, c.tolerance) == (4, 4, 5, 2.5)
    assert (c.n_letter_stations, c.n_word_stations, c.n_buckets) == (3, 7, 68)
    assert (c.bucket_capacity, c.bundle_size, c.initial_inventory, c.number_of_words) == (52, 4, 0.8, 10)
    assert (c.word_station_capacity, c.letter_station_capacity) == (7, 7)
    assert (c.bucket_to_letter_time, c.word_completion_time, c.letter_to_bucket_time) == (2, 5, 3)
    assert (c.bucket_pickup_setdown_time, c.collision_penalty_time) == (0.5, 0.5)
    assert (c.max_velocity, c.max_acceleration) == (50, 100)
    assert len(c.colour_probabilities) == 16
    assert c.colour_probabilities[0] == 0.296 and c.colour_probabilities[-1] == 0.018
    assert math.isclose(sum(c.colour_probabilities), 1.001)
    assert c.storage_registers_one_empty_cell is True
    assert c.release_robot_on_unservable_request is False
    assert c.validate() is c


def test_yaml_mirrors_the_dataclass_defaults():
    values = yaml.safe_load(YAML_PATH.read_text())
    assert set(values) == {f.name for f in fields(WorldConfig)}
    assert WorldConfig.from_mapping(values) == WorldConfig()


@pytest.mark.parametrize(
    ("key", "value"),
    [
        ("map_width", 0.0),
        ("map_height", -1.0),
        ("robot_radius", 0.0),
        ("tolerance", math.nan),
        ("max_velocity", math.inf),
        ("bucket_to_letter_time", -0.1),
        ("word_completion_time", -5.0),
        ("collision_penalty_time", -1.0),
        ("n_letter_stations", 0),
        ("n_word_stations", 0),
        ("n_buckets", 0),
        ("n_buckets", 2.5),
        ("bundle_size", 0),
        ("bucket_capacity", 3),
        ("initial_inventory", 1.2),
        ("initial_inventory", -0.1),
        ("number_of_words", 0),
        ("word_station_capacity", 0),
        ("letter_station_capacity", True),
        ("colour_probabilities", (0.5, 0.4)),
        ("colour_probabilities", (1.2, -0.2)),
        ("colour_probabilities", ()),
        ("colour_probabilities", (1 / 17,) * 17),
        ("station_radius", 150.0),
    ],
)
def test_impossible_values_name_the_key(key, value):
    with pytest.raises(ValueError, match=rf"^{key}=.* must be "):
        WorldConfig().replace(**{key: value}).validate()


def test_more_buckets_than_storage_cells_is_rejected():
    # 2000 buckets in the 126 x 268 storage area: cells of about 4.1 x 4.1, narrower than a bucket (8).
    with pytest.raises(ValueError, match=r"^n_buckets=2000 .*bucket diameter"):
        WorldConfig(n_buckets=2000).validate()
    WorldConfig(n_buckets=400).validate()  # cells 8.4 x 8.4 still hold a bucket


def test_map_too_small_for_storage_is_rejected():
    with pytest.raises(ValueError, match=r"^map_width="):
        WorldConfig(map_width=70.0).validate()


def test_from_mapping_rejects_unknown_keys():
    with pytest.raises(ValueError, match=r"^n_bucket: unknown world key"):
        WorldConfig.from_mapping({"n_bucket": 5})


def test_from_mapping_validates():
    with pytest.raises(ValueError, match=r"^word_completion_time="):
        WorldConfig.from_mapping({"word_completion_time": -1})
