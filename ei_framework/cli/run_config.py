"""Turns a composed Hydra config into validated run specs, before anything is simulated.

Every mistake is reported with the offending key and what would be allowed; nothing is clamped.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

from ei_framework.api import ALLOCATORS, METHODS, ConfigError, Registry, build_params
from ei_framework.sim.motion import MotionConfig
from ei_framework.sim.run_spec import PluginChoice, RunSpec
from ei_framework.world.config import WorldConfig

TOP_LEVEL_KEYS = frozenset(
    {
        "world",
        "motion",
        "allocator",
        "method",
        "robots",
        "seed",
        "replications",
        "jobs",
        "duration",
        "window",
        "dt",
        "use_reflexes",
        "render",
        "results_file",
    }
)
RENDER_CHOICES = ("none", "png", "gif")
HEX_PACKING_DENSITY = math.pi / (2 * math.sqrt(3))


def _number(cfg: dict[str, Any], key: str, kind: type) -> Any:
    value = cfg[key]
    if isinstance(value, bool) or not isinstance(value, int | float) or (kind is int and not isinstance(value, int)):
        raise ConfigError(f"{key}={value!r} is invalid: must be {'an integer' if kind is int else 'a number'}")
    return kind(value)


def _plugin(cfg: dict[str, Any], group: str, registry: Registry) -> PluginChoice:
    values = dict(cfg.get(group) or {})
    if "name" not in values:
        raise ConfigError(f"{group}.name is missing; allowed: {', '.join(registry.names())}")
    name = values.pop("name")
    cls = registry.get(name)
    return PluginChoice(name, build_params(cls, group, values))


def _world(values: dict[str, Any]) -> WorldConfig:
    try:
        return WorldConfig.from_mapping(values)
    except (ValueError, TypeError) as error:
        raise ConfigError(f"world.{error}") from None


def specs_from_config(cfg: dict[str, Any]) -> list[RunSpec]:
    """One RunSpec per replication of the job described by ``cfg`` (a plain, resolved mapping)."""
    unknown = sorted(set(cfg) - TOP_LEVEL_KEYS)
    if unknown:
        raise ConfigError(f"{unknown[0]}: unknown key; allowed top-level keys: {', '.join(sorted(TOP_LEVEL_KEYS))}")
    world = _world(dict(cfg["world"]))
    motion = MotionConfig.from_mapping(dict(cfg["motion"]))
    allocator = _plugin(cfg, "allocator", ALLOCATORS)
    method = _plugin(cfg, "method", METHODS)

    robots = _number(cfg, "robots", int)
    seed = _number(cfg, "seed", int)
    replications = _number(cfg, "replications", int)
    jobs = _number(cfg, "jobs", int)
    duration = _number(cfg, "duration", float)
    window = _number(cfg, "window", float)
    dt = _number(cfg, "dt", float)
    if robots < 1:
        raise ConfigError(f"robots={robots} is invalid: must be >= 1")
    footprint = robots * math.pi * world.robot_radius**2
    if footprint > HEX_PACKING_DENSITY * world.map_width * world.map_height:
        raise ConfigError(
            f"robots={robots} is impossible: {robots} discs of radius {world.robot_radius} cannot fit on a "
            f"{world.map_width} x {world.map_height} map; use fewer robots or a larger world.map_width/height"
        )
    if seed < 0:
        raise ConfigError(f"seed={seed} is invalid: must be >= 0")
    if replications < 1:
        raise ConfigError(f"replications={replications} is invalid: must be >= 1")
    if jobs < 1:
        raise ConfigError(f"jobs={jobs} is invalid: must be >= 1")
    if not (math.isfinite(duration) and duration > 0):
        raise ConfigError(f"duration={duration} is invalid: must be a finite number of seconds > 0")
    if not (0 < window <= duration):
        raise ConfigError(f"window={window} is invalid: must be in (0, duration={duration}] seconds")
    # A robot at full speed must not cross more than 0.9 of a diameter per step, or it could tunnel
    # through a disc between two collision tests (the reference's upper step bound).
    max_dt = 1.8 * world.robot_radius / world.max_velocity
    if not (0 < dt <= max_dt):
        raise ConfigError(f"dt={dt} is invalid: must be in (0, {max_dt:g}] seconds (anti-tunnelling bound)")
    if cfg["render"] not in RENDER_CHOICES:
        raise ConfigError(f"render={cfg['render']!r} is invalid; allowed: {', '.join(RENDER_CHOICES)}")
    if not isinstance(cfg["use_reflexes"], bool):
        raise ConfigError(f"use_reflexes={cfg['use_reflexes']!r} is invalid: must be true or false")

    base = RunSpec(
        world=world,
        motion=motion,
        allocator=allocator,
        method=method,
        robots=robots,
        seed=seed,
        duration_s=duration,
        window_s=window,
        dt_s=dt,
        use_reflexes=cfg["use_reflexes"],
        record=cfg,
    )
    return [dataclasses.replace(base, seed=seed + k) for k in range(replications)]
