"""Where the Hydra configs live: inside the installed package, or at the top of a source checkout."""

from __future__ import annotations

from pathlib import Path


def conf_dir() -> Path:
    """The installed copy (``ei_framework/conf``) wins; an editable or source checkout uses ``conf/``.

    The configs are this folder plus one node per registered plugin, generated from its ``Params``
    (``plugin_configs``). They are registered here, once, so that everything that composes ei-run's
    configs -- ei-run itself, the tests, the benchmarks -- finds the same ones.
    """
    from ei_framework.cli.plugin_configs import register_plugin_configs  # imports the plugins

    register_plugin_configs()
    package = Path(__file__).resolve().parents[1]
    for candidate in (package / "conf", package.parent / "conf"):
        if (candidate / "config.yaml").is_file():
            return candidate
    raise FileNotFoundError(f"ei_framework's Hydra configs were not found beside {package}")
