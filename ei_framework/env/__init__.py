"""``ei_framework.env``: the warehouse as a PettingZoo AEC environment whose decision points are conflicts.

Robots are the agents; each acts only at its own conflicts, choosing one of the configured action set's
coordination methods, and is rewarded with the negated reward plugin's cost (EI by default) of its previous
choice. Made as PettingZoo environments are::

    from ei_framework.env import env

    warehouse = env(["robots=20", "actions=paper_base"])
    warehouse.reset(seed=0)
    for agent in warehouse.agent_iter():
        observation, reward, terminated, truncated, info = warehouse.last()
        warehouse.step(None if terminated or truncated else policy(observation))

Needs the ``env`` extra (``pip install 'ei-framework[env]'``: PettingZoo and Gymnasium).
"""

from __future__ import annotations

try:
    import pettingzoo  # noqa: F401
except ImportError as error:  # pragma: no cover - depends on the install
    raise ImportError(
        "ei_framework.env needs PettingZoo: pip install 'ei-framework[env]' (pettingzoo, gymnasium)"
    ) from error

from typing import Any

from pettingzoo.utils import wrappers

from ei_framework.env.warehouse_env import WarehouseEnv
from ei_framework.run_api import Overrides


def raw_env(overrides: Overrides = None, **kwargs: Any) -> WarehouseEnv:
    """The environment without PettingZoo's checking wrappers (``WarehouseEnv``'s keywords apply)."""
    return WarehouseEnv(overrides, **kwargs)


def env(overrides: Overrides = None, **kwargs: Any) -> Any:
    """The environment in PettingZoo's ``OrderEnforcingWrapper``, which checks that calls come in order.

    ``AssertOutOfBoundsWrapper`` is left out: ``step`` itself refuses an action outside the space with a
    ValueError that lists the actions, and the second wrapper's attribute forwarding cost about 40 us per
    decision here, as much as building the observation.
    """
    return wrappers.OrderEnforcingWrapper(raw_env(overrides, **kwargs))


__all__ = ["WarehouseEnv", "env", "raw_env"]
