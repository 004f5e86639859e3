"""Turns a composed Hydra config into validated run specs, before anything is simulated.

Every mistake is reported with the offending key and what would be allowed; nothing is clamped.
"""

from __future__ import annotations

import dataclasses
import math
import re
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, overload

import numpy as np
from omegaconf import OmegaConf

from ei_framework import _kernel
from ei_framework.api import (
    ALLOCATORS,
    LEARNERS,
    METHODS,
    REWARDS,
    STATE_FEATURES,
    ConfigError,
    Registry,
    build_params,
)
from ei_framework.cli.conf_dir import conf_dir
from ei_framework.sim.motion import MotionConfig, fleet_params
from ei_framework.sim.run_spec import PluginChoice, RunSpec
from ei_framework.world.config import WorldConfig
from ei_framework.world.waypoint_layout import WaypointLayout

TOP_LEVEL_KEYS = frozenset(
    {
        "world",
        "motion",
        "allocator",
        "method",
        "learner",
        "actions",
        "reward",
        "state",
        "robots",
        "seed",
        "replications",
        "jobs",
        "duration",
        "window",
        "warmup",
        "dt",
        "use_reflexes",
        "use_kernel_learner",
        "render",
        "results_file",
        "run_cache",
        "world_suffix",
    }
)
RENDER_CHOICES = ("none", "png", "gif")
REFERENCE_DT = "reference"
HEX_PACKING_DENSITY = math.pi / (2 * math.sqrt(3))
NO_ACTION_SET = "none"
MAX_STATES = 2**31 - 1
"""States a learner may have: the kernel indexes them with a C++ int."""
MAX_REPLICATIONS = 10_000
"""Seeds one job may run: its results file, rewritten after each replication, grows by a few kB per seed."""


def time_step(value: Any, world: WorldConfig) -> float | None:
    """``dt``: ``reference`` (None, the reference's variable step) or a fixed step in seconds.

    A robot at full speed must not cross more than 0.9 of a diameter per step, or it could tunnel through
    a disc between two collision tests (the reference's upper step bound).
    """
    if value == REFERENCE_DT:
        return None
    max_dt = 1.8 * world.robot_radius / world.max_velocity
    if isinstance(value, bool) or not isinstance(value, int | float) or not (0 < value <= max_dt):
        raise ConfigError(
            f"dt={value!r} is invalid: must be {REFERENCE_DT!r} (the reference's time advance) or a fixed "
            f"step in (0, {max_dt:g}] seconds (anti-tunnelling bound)"
        )
    return float(value)


def _number(cfg: dict[str, Any], key: str, kind: type) -> Any:
    value = cfg[key]
    if (
        isinstance(value, bool)
        or not isinstance(value, int | float)
        or (kind is int and not isinstance(value, int))
    ):
        raise ConfigError(
            f"{key}={value!r} is invalid: must be {'an integer' if kind is int else 'a number'}"
        )
    return kind(value)


def _plugin(cfg: dict[str, Any], group: str, registry: Registry) -> PluginChoice:
    return _choice(dict(cfg.get(group) or {}), group, registry)


def _choice(values: dict[str, Any], key: str, registry: Registry) -> PluginChoice:
    if "name" not in values:
        raise ConfigError(f"{key}.name is missing; allowed: {', '.join(registry.names())}")
    name = values.pop("name")
    try:
        cls = registry.get(name)
    except ConfigError as error:
        raise ConfigError(f"{key}.name: {error}") from None
    return PluginChoice(name, build_params(cls, key, values))


def _actions(cfg: dict[str, Any]) -> tuple[str, tuple[PluginChoice, ...]]:
    """The action set: an explicit ``methods`` list, or a ``sweep`` of methods over duration values."""
    group = dict(cfg.get("actions") or {})
    name = str(group.pop("name", NO_ACTION_SET))
    methods = group.pop("methods", None) or []
    if not isinstance(methods, list):
        raise ConfigError(f"actions.methods={methods!r} is invalid: must be a list of methods")
    sweep = group.pop("sweep", None)
    if group:
        raise ConfigError(f"actions.{sorted(group)[0]}: unknown key; allowed: name, methods, sweep")
    if sweep is not None:
        sweep = dict(sweep)
        unknown = sorted(set(sweep) - {"methods", "duration_ms"})
        if unknown or "methods" not in sweep or "duration_ms" not in sweep:
            raise ConfigError("actions.sweep must have exactly the keys methods and duration_ms")
        for key in ("methods", "duration_ms"):
            if not isinstance(sweep[key], list) or not sweep[key]:
                raise ConfigError(f"actions.sweep.{key}={sweep[key]!r} is invalid: must be a non-empty list")
        methods += [{"name": m, "duration_ms": d} for m in sweep["methods"] for d in sweep["duration_ms"]]
    if name != NO_ACTION_SET and not methods:
        # An empty set would fall back to the single `method` while the label still names the set.
        raise ConfigError(
            f"actions={name} has no actions: actions.methods (or actions.sweep) must list at least one "
            f"method; use actions={NO_ACTION_SET} to run the single method of the method group"
        )
    choices: list[PluginChoice] = []
    for k, entry in enumerate(methods):
        if not isinstance(entry, dict):
            raise ConfigError(
                f"actions.methods[{k}] must be a mapping like {{name: repel, duration_ms: 200}}"
            )
        choice = _choice(dict(entry), f"actions.methods[{k}]", METHODS)
        if choice in choices:
            # Two equal actions would share one label and split one method's statistics between them.
            raise ConfigError(
                f"actions.methods[{k}] repeats actions.methods[{choices.index(choice)}] ({choice.name} with "
                "the same parameters); every action of a set must differ"
            )
        choices.append(choice)
    return name, tuple(choices)


def configured_action_set(name: str) -> tuple[PluginChoice, ...]:
    """The actions of ``conf/actions/<name>.yaml``, checked as ``actions=<name>`` is.

    Benchmarks and tests that need the paper's sets read them here instead of restating them.
    """
    group = OmegaConf.to_container(OmegaConf.load(conf_dir() / "actions" / f"{name}.yaml"))
    return _actions({"actions": group})[1]


def _state(cfg: dict[str, Any]) -> tuple[PluginChoice, ...]:
    entries = cfg.get("state") or []
    if not isinstance(entries, list):
        raise ConfigError(f"state={entries!r} is invalid: must be a list such as [position, heading]")
    choices = []
    for k, entry in enumerate(entries):
        if not isinstance(entry, str | dict):
            raise ConfigError(
                f"state[{k}]={entry!r} is invalid: must be a feature name "
                f"({', '.join(STATE_FEATURES.names())}) or a mapping such as {{name: position, x_cells: 10}}"
            )
        values = {"name": entry} if isinstance(entry, str) else dict(entry)
        choices.append(_choice(values, f"state[{k}]", STATE_FEATURES))
    names = [c.name for c in choices]
    if len(set(names)) != len(names):
        raise ConfigError(f"state={names} is invalid: a feature may appear only once")
    return tuple(choices)


def _check_state_space(state: tuple[PluginChoice, ...], world: WorldConfig) -> None:
    """The states of all features together must fit the learners' state index (the kernel's int).

    The Python learners would take more (their tables are sparse), but whether a config is valid must
    not depend on which path runs it.
    """
    sizes = [STATE_FEATURES.get(c.name)(c.params, world).size for c in state]
    if math.prod(sizes) > MAX_STATES:
        raise ConfigError(
            f"state={[c.name for c in state]} has {' x '.join(map(str, sizes))} = {math.prod(sizes):,} "
            f"states; at most {MAX_STATES:,} (use fewer cells or bins)"
        )


# The kernel's name of each FleetParams field the config sets, and the config key it comes from.
KERNEL_FIELD_KEYS = {
    "width": "world.map_width",
    "height": "world.map_height",
    "min_step": "world.tolerance",
    "max_step": "world.robot_radius",
    "dt": "dt",
    "max_speed": "world.max_velocity",
    "max_accel": "world.max_acceleration",
    "collision_penalty": "world.collision_penalty_time",
    "arrival_tolerance": "world.tolerance",
    "cone_half_angle": "motion.cone_half_angle_rad",
    "cone_lookahead": "motion.lookahead_radii",
    "evade_radius": "motion.evade_radius_radii",
    "evade_wait_probability": "motion.evade_wait_probability",
    "evade_exit_probability": "motion.evade_exit_probability",
    "reference_dt": "motion.reference_dt_s",
    "stuck_evaluations": "motion.stuck_evaluations",
}


def _check_kernel_params(world: WorldConfig, motion: MotionConfig, dt: float | None) -> None:
    """Let the kernel check its parameters now, and name the config key of any field it refuses.

    Each key may be valid alone while a product leaves the kernel's range (``motion.lookahead_radii=1e308``
    times the robot radius is infinite). An empty fleet is built: the kernel validates on construction.
    """
    params = fleet_params(world, motion, dt=dt, seed=0)
    empty = _kernel.Discs(np.zeros((0, 2)), np.zeros(0))
    try:
        _kernel.Fleet(params, empty, empty)
    except ValueError as error:
        field = str(error).split(" ", 1)[0]
        key = KERNEL_FIELD_KEYS.get(field)
        if key is None:
            raise ConfigError(f"the kernel refuses this world and motion: {error}") from None
        section, _, name = key.partition(".")
        value = getattr(world if section == "world" else motion, name) if name else dt
        raise ConfigError(f"{key}={value!r} is invalid: the kernel refuses it ({error})") from None


def _check_allocator_world(allocator: PluginChoice, world: WorldConfig) -> None:
    """Refuse an allocator that does not fit the world's books.

    An allocator that reads a waypoint graph (``needs_waypoints``) has one only in the greedy world
    (``world.layout=waypoints``, ``world=greedy``). That world's core leaves the storage books to its
    allocator at the robots' events (``docs/greedy-world.md`` 8.7), which only such an allocator keeps;
    the simple world's allocators would never free a spot there. Either mismatch could only fail mid-run.
    """
    needs = ALLOCATORS.get(allocator.name).needs_waypoints
    greedy = world.layout == "waypoints"
    if needs == greedy:
        return
    usable = [name for name, cls in ALLOCATORS.items() if cls.needs_waypoints == greedy]
    if needs:
        reason = "reads a waypoint graph, which only world=greedy (world.layout=waypoints) has"
    else:
        reason = (
            "keeps the simple world's storage books, and world.layout=waypoints (world=greedy) leaves "
            "them to an allocator that reads its waypoint graph"
        )
    raise ConfigError(
        f"allocator={allocator.name} does not fit world.layout={world.layout}: it {reason}; allowed "
        f"allocators with world.layout={world.layout}: {', '.join(usable)}"
    )


def _check_waypoint_layout(world: WorldConfig) -> None:
    """Build the greedy world's layout now, so that a map it cannot route fails before the run, by key."""
    if world.layout != "waypoints":
        return
    try:
        WaypointLayout.from_config(world)
    except ValueError as error:
        raise ConfigError(f"world.{error} (world.layout=waypoints)") from None


def _world(values: dict[str, Any]) -> WorldConfig:
    try:
        return WorldConfig.from_mapping(values)
    except (ValueError, TypeError) as error:
        raise ConfigError(f"world.{error}") from None


def _check_world_suffix(suffix: object) -> None:
    """The experiments' folders end in it (``multirun/fig2_greedy``), so it must stay one plain name part."""
    if not (
        isinstance(suffix, str) and re.fullmatch(r"[A-Za-z0-9_.-]*", suffix) and suffix.strip(".") == suffix
    ):
        raise ConfigError(
            f"world_suffix={suffix!r} is invalid: must be empty or letters, digits, '_', '-' and inner '.' "
            "(it ends the experiment folder names)"
        )


def specs_from_config(cfg: dict[str, Any], *, outside_learner: bool = False) -> Replications:
    """One RunSpec per replication of the job described by ``cfg`` (a plain, resolved mapping).

    ``outside_learner``: the decisions come from outside (``ei_framework.env``), so ``state`` features are
    observations and need no multi-state learner.
    """
    unknown = sorted(set(cfg) - TOP_LEVEL_KEYS)
    if unknown:
        raise ConfigError(
            f"{unknown[0]}: unknown key; allowed top-level keys: {', '.join(sorted(TOP_LEVEL_KEYS))}"
        )
    world = _world(dict(cfg["world"]))
    motion = MotionConfig.from_mapping(dict(cfg["motion"]))
    _check_waypoint_layout(world)
    allocator = _plugin(cfg, "allocator", ALLOCATORS)
    _check_allocator_world(allocator, world)
    method = _plugin(cfg, "method", METHODS)
    learner = _plugin(cfg, "learner", LEARNERS)
    reward = _plugin(cfg, "reward", REWARDS)
    actions_name, actions = _actions(cfg)
    state = _state(cfg)
    # A state given to a learner that ignores it would be silently dropped: refuse it instead.
    if state and not outside_learner and not LEARNERS.get(learner.name).uses_state:
        raise ConfigError(
            f"state={[c.name for c in state]} has no effect with learner={learner.name}; "
            "state features need a multi-state learner such as multistate_q"
        )

    _check_world_suffix(cfg.get("world_suffix", ""))
    robots = _number(cfg, "robots", int)
    seed = _number(cfg, "seed", int)
    replications = _number(cfg, "replications", int)
    jobs = _number(cfg, "jobs", int)
    duration = _number(cfg, "duration", float)
    window = _number(cfg, "window", float)
    warmup = _number(cfg, "warmup", float)
    dt = time_step(cfg["dt"], world)
    _check_kernel_params(world, motion, dt)
    _check_state_space(state, world)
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
    if not 1 <= replications <= MAX_REPLICATIONS:
        raise ConfigError(
            f"replications={replications} is invalid: must be in [1, {MAX_REPLICATIONS}] per job (the job "
            "rewrites its results file after each one); split more seeds over jobs, e.g. -m seed=0,10000"
        )
    if jobs < 1:
        raise ConfigError(f"jobs={jobs} is invalid: must be >= 1")
    if not (math.isfinite(duration) and duration > 0):
        raise ConfigError(f"duration={duration} is invalid: must be a finite number of seconds > 0")
    if not (math.isfinite(warmup) and warmup >= 0):
        raise ConfigError(
            f"warmup={warmup} is invalid: must be a finite number of seconds >= 0 (0: no warm-up)"
        )
    if not (0 < window <= duration):
        raise ConfigError(f"window={window} is invalid: must be in (0, duration={duration}] seconds")
    if cfg["render"] not in RENDER_CHOICES:
        raise ConfigError(f"render={cfg['render']!r} is invalid; allowed: {', '.join(RENDER_CHOICES)}")
    for flag in ("use_reflexes", "use_kernel_learner"):
        if not isinstance(cfg[flag], bool):
            raise ConfigError(f"{flag}={cfg[flag]!r} is invalid: must be true or false")

    base = RunSpec(
        world=world,
        motion=motion,
        allocator=allocator,
        method=method,
        learner=learner,
        reward=reward,
        actions=actions,
        actions_name=actions_name,
        state=state,
        robots=robots,
        seed=seed,
        duration_s=duration,
        window_s=window,
        warmup_s=warmup,
        dt_s=dt,
        use_reflexes=cfg["use_reflexes"],
        use_kernel_learner=cfg["use_kernel_learner"],
        record=cfg,
    )
    return Replications(base, range(seed, seed + replications))


@dataclass(frozen=True)
class Replications(Sequence[RunSpec]):
    """A job's replications, made one at a time: the same spec with seeds ``seeds`` (lazy, so cheap).

    Attributes:
        base: The spec every replication shares but for its seed.
        seeds: The seeds, in run order (a ``range`` for a whole job).
    """

    base: RunSpec
    seeds: Sequence[int]

    def __len__(self) -> int:
        return len(self.seeds)

    @overload
    def __getitem__(self, index: int) -> RunSpec: ...

    @overload
    def __getitem__(self, index: slice) -> Replications: ...

    def __getitem__(self, index: int | slice) -> RunSpec | Replications:
        if isinstance(index, slice):
            return Replications(self.base, self.seeds[index])
        return dataclasses.replace(self.base, seed=self.seeds[index])

    def without_seeds(self, done: set[int]) -> Replications:
        """The replications whose seed is not in ``done`` (the finished ones of a resumed job)."""
        if not done:
            return self
        return Replications(self.base, [s for s in self.seeds if s not in done])
