"""Adds the example package's configs to Hydra's search path, so ``ei-run actions=zigzag_mix`` resolves.

``method=zigzag`` and ``learner=softmax_q`` need no file: ei-run generates their nodes from the plugins'
``Params`` dataclasses.

Hydra imports every module under the ``hydra_plugins`` namespace package at start-up and calls each
search-path plugin it finds; this module must stay cheap to import, since every Hydra app pays for it.
"""

from hydra.core.config_search_path import ConfigSearchPath
from hydra.plugins.search_path_plugin import SearchPathPlugin


class EiExamplePluginSearchPath(SearchPathPlugin):
    """Appends ``pkg://ei_example_plugin.conf``: its ``actions`` group merges with ei-run's."""

    def manipulate_search_path(self, search_path: ConfigSearchPath) -> None:
        """Append after ei-run's own configs, so a built-in config of the same name wins."""
        search_path.append(provider="ei-example-plugin", path="pkg://ei_example_plugin.conf")
