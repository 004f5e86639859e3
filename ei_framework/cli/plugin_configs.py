"""One source of truth for plugin defaults: each plugin's Hydra node is generated from its ``Params``.

For every registered coordination method, learner, allocator and reward, a node ``{name: <plugin>,
<field>: <default>, ...}`` is stored in Hydra's ConfigStore under the plugin's group (``method/repel``,
``learner/stateless_q``), so ``method=repel`` selects it and ``method.duration_ms=50`` overrides it, and
no YAML file restates the defaults that ``ei-plugins`` shows and the run uses.

The nodes are plain mappings, not typed structured configs, and they accept keys they do not have (not
in struct mode): ``ei-run`` checks every value itself (``build_params``) and names the plugin's allowed
parameters. That is what lets ``ei-run -m +experiment=fig2 line=repel_20,noise_20 method.duration_ms=50``
work: before launching, Hydra composes one config with the sweep's choices at their defaults
(``line=original``, whose method has no ``duration_ms``), and a struct node refused the override there
with advice (``+method...``) that then failed in the jobs. In every job the command line is applied after
the line, so it wins; a job whose method lacks the key is refused by name. A YAML file of the same name
earlier in the search path (ei-run's own ``conf/`` or a package's) replaces the generated node, and with
it all of this; the built-in groups have none.
"""

from __future__ import annotations

import dataclasses
import enum
from typing import Any

from hydra.core.config_store import ConfigStore
from omegaconf import DictConfig, OmegaConf

from ei_framework.api import ALLOCATORS, LEARNERS, METHODS, REWARDS, Registry

GROUPS: dict[str, Registry] = {
    "method": METHODS,
    "learner": LEARNERS,
    "allocator": ALLOCATORS,
    "reward": REWARDS,
}
MISSING = "???"
"""OmegaConf's mark of a value that must be given: a parameter without a default."""

_stored: set[tuple[str, str]] = set()


def _plain(value: Any) -> Any:
    """A default as YAML would hold it: tuples become lists, enums their values."""
    if isinstance(value, enum.Enum):
        return value.value
    if isinstance(value, tuple | list):
        return [_plain(v) for v in value]
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    return value


def _default(field: dataclasses.Field[Any]) -> Any:
    if field.default is not dataclasses.MISSING:
        return _plain(field.default)
    if field.default_factory is not dataclasses.MISSING:
        return _plain(field.default_factory())
    return MISSING


def plugin_node(name: str, cls: type) -> dict[str, Any]:
    """The config values of plugin ``name``: its name and every ``Params`` field with its default."""
    node: dict[str, Any] = {"name": name}
    for field in dataclasses.fields(cls.Params):  # type: ignore[attr-defined]
        node[field.name] = _default(field)
    return node


def open_node(values: dict[str, Any]) -> DictConfig:
    """``values`` as a config node that takes keys it lacks (struct off), whatever its parent's mode."""
    node = OmegaConf.create(values)
    OmegaConf.set_struct(node, False)
    return node


def register_plugin_configs() -> None:
    """Store the node of every registered plugin not stored yet (a plugin registered later gets its own)."""
    store = ConfigStore.instance()
    for group, registry in GROUPS.items():
        for name, cls in registry.items():
            if (group, name) not in _stored:
                _stored.add((group, name))  # first, so that a plugin importing conf_dir does not recurse
                node = open_node(plugin_node(name, cls))
                store.store(group=group, name=name, node=node, provider="ei_framework")
