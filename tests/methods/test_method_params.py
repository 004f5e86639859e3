"""Bad method parameters are refused before a run starts, naming the key and what would be allowed."""

import math

import pytest

from ei_framework.api import METHODS, ConfigError, build_params
from tests.methods.methodkit import CENTRE, fleet_of, make_method

TIMED = [
    "best_evade", "repel", "noise", "aggression", "dynamic_window",
    "north", "east", "south", "west", "left", "right", "forward", "back",
]  # fmt: skip


@pytest.mark.parametrize("name", TIMED)
@pytest.mark.parametrize("bad", [0.0, -20.0, math.inf, math.nan])
def test_duration_must_be_positive_and_finite(name, bad):
    params_cls = METHODS.get(name).Params
    with pytest.raises(ValueError, match=r"^duration_ms=\S+ is invalid: must be finite and > 0"):
        params_cls(duration_ms=bad).validate()


@pytest.mark.parametrize("name", TIMED)
def test_config_errors_carry_the_method_prefix(name):
    with pytest.raises(ConfigError, match=r"^method\.duration_ms=-5\.0 is invalid"):
        build_params(METHODS.get(name), "method", {"duration_ms": -5})


@pytest.mark.parametrize(
    ("name", "key", "value", "rule"),
    [
        ("noise", "spread_deg", -1.0, "in \\[0, 180\\]"),
        ("noise", "spread_deg", 190.0, "in \\[0, 180\\]"),
        ("dynamic_window", "window_s", 0.0, "finite and > 0"),
        ("dynamic_window", "horizon_s", -1.0, "finite and > 0"),
        ("dynamic_window", "clearance_cap", math.inf, "finite and > 0"),
        ("dynamic_window", "headings", 0, ">= 1"),
        ("dynamic_window", "speeds", 0, ">= 1"),
        ("dynamic_window", "weight_goal", math.nan, "finite"),
        ("dynamic_window", "weight_speed", math.inf, "finite"),
    ],
)
def test_other_parameters_name_their_key(name, key, value, rule):
    with pytest.raises(ValueError, match=rf"^{key}=\S+ is invalid: must be {rule}"):
        METHODS.get(name).Params(**{key: value}).validate()


def test_defaults_are_valid_and_directions_default_to_the_papers_500_ms():
    for name in TIMED:
        METHODS.get(name).Params().validate()
    for name in ("north", "east", "south", "west", "left", "right", "forward", "back"):
        assert METHODS.get(name).Params().duration_ms == 500.0
    assert METHODS.get("noise").Params().spread_deg == 45.0


def test_unknown_parameter_lists_the_allowed_ones():
    with pytest.raises(ConfigError, match="allowed: duration_ms, spread_deg"):
        build_params(METHODS.get("noise"), "method", {"spread": 10})


def test_boundary_values_are_accepted():
    fleet = fleet_of([CENTRE])
    make_method("noise", fleet, duration_ms=0.001, spread_deg=180)
    make_method("noise", fleet, spread_deg=0)
    make_method("dynamic_window", fleet, headings=1, speeds=1, weight_goal=-1.0)
