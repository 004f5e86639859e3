"""The run an environment simulates: ``ei-run``'s composed and validated config, less what it replaces."""

from __future__ import annotations

from typing import Any

from ei_framework.api import LEARNERS, ConfigError
from ei_framework.cli.plugin_configs import plugin_node
from ei_framework.cli.run_config import specs_from_config
from ei_framework.run_api import Overrides, compose_config
from ei_framework.sim.run_spec import RunSpec


def env_spec(overrides: Overrides) -> RunSpec:
    """The validated run for ``overrides`` (as in ``ei_framework.run``), less what the environment replaces.

    The environment's caller is the learner, each ``reset`` is one replication (the next seed, or the one
    passed), and ``render()`` draws on request; so ``learner``, ``replications``, ``jobs`` and ``render``
    must keep their defaults rather than be silently ignored, as must ``run_cache``. ``results_file`` is
    unused: the environment writes no file (``summary()`` returns the record).
    """
    cfg = compose_config(overrides)
    default_learner = plugin_node("fixed", LEARNERS.get("fixed"))
    if cfg["learner"] != default_learner:
        raise ConfigError(
            f"learner={cfg['learner'].get('name')!r}: in ei_framework.env the caller chooses every action; "
            "leave learner at its default (the reward is still the configured reward plugin's)"
        )
    fixed: dict[str, Any] = {
        "replications": (1, "each reset() runs one replication: the next seed, or reset(seed=...)"),
        "jobs": (1, "the environment runs in the caller's process"),
        "render": ("none", "pass render_mode='rgb_array' to the environment and call render()"),
        "run_cache": (None, "the environment files no results; each reset() simulates"),
    }
    for key, (allowed, instead) in fixed.items():
        if cfg[key] != allowed:
            raise ConfigError(
                f"{key}={cfg[key]!r} is not used by ei_framework.env (allowed: {allowed}); {instead}"
            )
    return specs_from_config(cfg, outside_learner=True)[0]
