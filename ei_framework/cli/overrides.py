"""Command-line overrides of plugin parameters that also work while a sweep changes the plugin.

``ei-run -m +experiment=fig2 line=repel_20,noise_20 method.duration_ms=50`` should run both lines at 50 ms:
a line sets defaults, the command line wins. Each job's own config does exactly that, but before launching
a multirun Hydra composes one config with the sweep's choices left at their defaults (``line=original``,
whose method has no ``duration_ms``) and refuses the plain override there, with advice (``+method...``)
that then fails in the jobs. Hydra's ``++`` (set, or add if absent) passes that first composition and
still overrides the line's value in every job; a key the chosen plugin does not have is then refused by
``ei-run`` itself, naming the plugin's allowed parameters (``build_params``), before anything runs.
"""

from __future__ import annotations

import re

PLUGIN_GROUPS = ("method", "learner", "allocator", "reward")
_PLAIN_PLUGIN_KEY = re.compile(rf"^(?:{'|'.join(PLUGIN_GROUPS)})\.[A-Za-z_][\w.]*=")


def force_plugin_overrides(arguments: list[str]) -> list[str]:
    """``method.duration_ms=50`` -> ``++method.duration_ms=50``; every other argument unchanged."""
    return [f"++{a}" if _PLAIN_PLUGIN_KEY.match(a) else a for a in arguments]
