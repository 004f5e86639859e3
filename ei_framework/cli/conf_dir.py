"""Where the Hydra configs live: inside the installed package, or at the top of a source checkout."""

from __future__ import annotations

from pathlib import Path


def conf_dir() -> Path:
    """The installed copy (``ei_framework/conf``) wins; an editable or source checkout uses ``conf/``."""
    package = Path(__file__).resolve().parents[1]
    for candidate in (package / "conf", package.parent / "conf"):
        if (candidate / "config.yaml").is_file():
            return candidate
    raise FileNotFoundError(f"ei_framework's Hydra configs were not found beside {package}")
