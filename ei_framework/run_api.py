"""``ei_framework.run``: an ``ei-run`` job called from Python, returning its result records.

The config is composed with Hydra's compose API over the same shipped ``conf/`` (plugins' search-path
additions included) and validated by the same ``specs_from_config``, so a list of overrides means here
exactly what it means on the ``ei-run`` command line, and a mistake raises the error ``ei-run`` reports:
:class:`~ei_framework.api.ConfigError` or :class:`~ei_framework.api.PluginError` with the same message
(``ei-run`` prints it after ``ei-run: configuration error:``), or Hydra's own exception for an override
Hydra cannot apply. Nothing is simulated before the whole config has passed.
"""

from __future__ import annotations

import contextlib
import math
import numbers
import os
import re
from collections.abc import Iterator, Mapping, Sequence
from pathlib import Path
from typing import Any

from ei_framework.api import ConfigError

Overrides = Sequence[str] | Mapping[str, Any] | None
"""``["robots=60", "learner=stateless_q"]`` as on the command line, or ``{"robots": 60, ...}``."""

_PLAIN_KEY = re.compile(r"^[+~]{0,2}[A-Za-z_][\w.\-@/]*$")


def override_strings(overrides: Overrides) -> list[str]:
    """Command-line overrides from either form; a mapping's values keep their Python types.

    Strings are quoted, so ``{"dt": "reference"}`` stays a string and ``{"seed": "3"}`` stays the string
    ``'3'`` (which validation then refuses, as ``ei-run seed="'3'"`` is refused); lists and mappings
    become Hydra's ``[a,b]`` and ``{k: v}``.
    """
    if overrides is None:
        return []
    if isinstance(overrides, str):
        raise TypeError(f"overrides must be a list of strings or a mapping, not the string {overrides!r}")
    if isinstance(overrides, Mapping):
        out = []
        for key, value in overrides.items():
            if not isinstance(key, str) or not _PLAIN_KEY.match(key):
                raise ConfigError(f"{key!r}: not a config key; keys look like robots or world.gothru")
            out.append(f"{key}={_value_text(value, key)}")
        return out
    texts = list(overrides)
    for text in texts:
        if not isinstance(text, str):
            raise TypeError(f"overrides must be strings such as 'robots=60', got {text!r}")
    return texts


def _value_text(value: Any, key: str) -> str:
    """One value in Hydra's override grammar."""
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, numbers.Integral):
        return str(int(value))
    if isinstance(value, numbers.Real):
        number = float(value)
        if math.isnan(number):
            return "nan"
        if math.isinf(number):
            return "inf" if number > 0 else "-inf"
        return repr(number)
    if isinstance(value, str):
        return "'" + value.replace("\\", "\\\\").replace("'", "\\'") + "'"
    if isinstance(value, Mapping):
        return "{" + ", ".join(f"{k}: {_value_text(v, key)}" for k, v in value.items()) + "}"
    if isinstance(value, Sequence):
        return "[" + ",".join(_value_text(v, key) for v in value) + "]"
    raise ConfigError(
        f"{key}={value!r}: a config value must be a number, string, bool, None, list or mapping"
    )


def compose_config(overrides: Overrides = None) -> dict[str, Any]:
    """The resolved config ``ei-run`` would hand its job for ``overrides`` (no ``hydra`` node).

    Raises Hydra's exceptions for overrides it cannot apply (``Could not override 'foo'``, an unknown group
    option), as ``ei-run`` does. Not for use inside a running Hydra app, whose global state Hydra's compose
    API refuses to share.
    """
    from hydra import compose, initialize_config_dir
    from omegaconf import OmegaConf

    from ei_framework.cli.conf_dir import conf_dir

    with initialize_config_dir(version_base="1.3", config_dir=str(conf_dir()), job_name="ei_framework_run"):
        cfg = compose(config_name="config", overrides=override_strings(overrides))
    plain = OmegaConf.to_container(cfg, resolve=True)
    assert isinstance(plain, dict)
    plain.pop("hydra", None)
    return {str(k): v for k, v in plain.items()}


def run(
    overrides: Overrides = None, *, output_dir: str | os.PathLike[str] | None = None
) -> list[dict[str, Any]]:
    """Run the ``ei-run`` job that ``overrides`` describe and return its records, one per replication.

    Args:
        overrides: As on the ``ei-run`` command line (``["robots=60", "replications=3"]``) or as a
            mapping (``{"robots": 60, "replications": 3}``). Sweeps (``robots=10,20``) stay ``ei-run -m``'s.
        output_dir: None (the default) writes nothing and needs ``render=none``. A directory makes the
            call exactly ``ei-run``'s job with that directory as its output directory: ``results_file`` is
            written there after each replication, replications already in it for the same config are
            kept rather than re-run, ``render`` pictures are drawn there and the summary is printed. The
            process's working directory is that directory while the job runs (``ei-run`` changes into its
            own too), and is restored afterwards.

    Returns:
        The records ``ei-run`` writes to ``results.jsonl``, in seed order (``docs/python-api.md``).

    Raises:
        ConfigError, PluginError: the config is invalid; the message names the key and the allowed values.
    """
    from ei_framework.cli.run_config import specs_from_config

    cfg = compose_config(overrides)
    if output_dir is not None:
        from ei_framework.cli.run import run_job

        specs_from_config(cfg)  # refuse a bad config before the directory is made
        launch_dir = Path.cwd()  # where a relative run_cache starts, as for ei-run
        Path(output_dir).mkdir(parents=True, exist_ok=True)
        with _working_directory(Path(output_dir)):
            return run_job(cfg, launch_dir=launch_dir)
    specs = specs_from_config(cfg)
    if cfg["run_cache"] is not None:
        raise ConfigError(
            f"run_cache={cfg['run_cache']!r} reads and files results on disk: pass output_dir to "
            "ei_framework.run, or leave run_cache=null"
        )
    if cfg["render"] != "none":
        raise ConfigError(
            f"render={cfg['render']} draws files into the job's directory: pass output_dir to "
            "ei_framework.run, or leave render=none"
        )
    return _simulate(specs, cfg["jobs"])


def _simulate(specs: Sequence[Any], jobs: int) -> list[dict[str, Any]]:
    """The replications' records in seed order, on ``jobs`` processes as ``ei-run`` runs them."""
    from ei_framework.cli.run import run_one

    if jobs == 1 or len(specs) == 1:
        return [run_one(spec) for spec in specs]
    from ei_framework.cli.pool import pooled  # workers that die with their parent (issue 13, finding 8)

    return list(pooled(run_one, specs, min(jobs, len(specs))))


@contextlib.contextmanager
def _working_directory(path: Path) -> Iterator[None]:
    previous = Path.cwd()
    os.chdir(path)
    try:
        yield
    finally:
        os.chdir(previous)
