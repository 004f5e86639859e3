r"""Sweep job folders named after their overrides, made safe: nothing lands outside ``hydra.sweep.dir``.

The experiment configs name each job's folder after its overrides (``hydra.job.override_dirname``) so
that a rerun finds its results. Override values are free text, so ``robots=x/../../../escaped`` would name
a folder five levels above the sweep. ``${ei_safe_dirname:...}`` turns the name into one path component:
``%``, ``/``, ``\\`` and NUL are percent-encoded (reversibly, so two different overrides never share a
folder, and ordinary names such as ``line=repel_20,robots=10`` stay as they were), and a name of only
dots is encoded too.
"""

from __future__ import annotations

from omegaconf import OmegaConf

RESOLVER = "ei_safe_dirname"
_ENCODED = {"%": "%25", "/": "%2F", "\\": "%5C", "\0": "%00"}


def safe_dirname(name: object) -> str:
    """``name`` as a single folder name that cannot climb out of its parent."""
    text = "".join(_ENCODED.get(c, c) for c in str(name))
    if text.strip(".") == "":  # "", "." and ".." would be the parent itself or above it
        text = text.replace(".", "%2E") or "%00"
    return text


def register() -> None:
    """Make the resolver available to the configs (idempotent; ``ei-run`` calls it on import)."""
    if not OmegaConf.has_resolver(RESOLVER):
        OmegaConf.register_new_resolver(RESOLVER, safe_dirname)
