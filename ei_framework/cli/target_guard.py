"""Refuses command-line overrides that would make Hydra call a project function as a ``_target_``.

Hydra instantiates any dotted name given as a ``_target_`` (callbacks, launchers, sweepers), and hands
its logging configs to ``logging.config.dictConfig``, which calls ``()`` factories and ``class`` names;
so one override string could call, say, the results writer with a path of its choosing. The project's
callables are not written for that; only the ones meant as Hydra targets (below) may be named. Other
targets (Hydra's own plugins, the user's code) are the user's business and are left to Hydra. Config files
are not checked: a YAML file the user wrote or chose is theirs.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator
from typing import Any

from hydra.core.override_parser.overrides_parser import OverridesParser
from hydra.errors import HydraException

from ei_framework.api import ConfigError

PROJECT_PACKAGES = ("ei_framework", "ei_plugins")
MEANT_AS_TARGETS = frozenset(
    {
        "ei_framework.report.progress.SweepProgress",
        "ei_framework.launchers.ray_local.LocalOnlyRay",
    }
)


# Keys whose value names a callable: Hydra's instantiate, and logging's dictConfig factories and classes
# (Hydra's job_logging and hydra_logging are handed to dictConfig).
CALLABLE_KEYS = frozenset({"_target_", "()", "class"})


def _targets(key: str, value: Any) -> Iterator[str]:
    """Every callable named in an override's key and (possibly nested) value."""
    if key.rsplit(".", 1)[-1] in CALLABLE_KEYS and isinstance(value, str):
        yield value
    if isinstance(value, dict):
        for k, v in value.items():
            yield from _targets(str(k), v)
    elif isinstance(value, list | tuple):
        for v in value:
            yield from _targets("", v)


def _values(override: Any) -> Iterator[Any]:
    if override.is_sweep_override():
        yield from override.sweep_iterator()
    else:
        yield override.value()


def refuse_project_targets(arguments: Iterable[str]) -> None:
    """Raise ConfigError if an override names a project callable not meant as a Hydra target.

    ``arguments`` is the command line; options (``-m``, ``--config-dir``) are skipped. An override Hydra
    cannot parse is left for Hydra to report.
    """
    overrides = [a for a in arguments if "=" in a and not a.startswith("-")]
    try:
        parsed = OverridesParser.create().parse_overrides(overrides)
    except HydraException:
        return
    for override in parsed:
        for value in _values(override):
            for target in _targets(override.key_or_group, value):
                name = target.strip()
                if name.split(".", 1)[0] in PROJECT_PACKAGES and name not in MEANT_AS_TARGETS:
                    raise ConfigError(
                        f"{override.key_or_group}: _target_={name} is refused: project functions are not "
                        f"Hydra targets; allowed project targets: {', '.join(sorted(MEANT_AS_TARGETS))}"
                    )
