"""Resuming a job: which replications its results file already holds, and a failed job's error report.

A sweep re-run with the same command lands every job in the same folder (the experiment configs name the
folder after the job's overrides). A record counts as finished when its resolved config equals the job's
config up to the keys that do not change a replication's result (how many seeds the job has, how many
processes run them, rendering, the results file name, the run cache) and its seed is one the job asks for.
"""

from __future__ import annotations

import json
import logging
import traceback
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from ei_framework.api import ConfigError
from ei_framework.results_file import RESULTS_SUFFIX, load_keeping_good, locked, write_jsonl_atomically

log = logging.getLogger("ei_framework.run")  # ei-run's messages go to its log (and run.log)

# Keys of the job config that do not change any single replication's record.
VOLATILE_KEYS = frozenset({"replications", "jobs", "render", "results_file", "run_cache", "seed"})


def comparable(config: dict[str, Any]) -> dict[str, Any]:
    """The config as it reads back from JSON, without the volatile keys."""
    plain = json.loads(json.dumps(config, sort_keys=True))
    return {k: v for k, v in plain.items() if k not in VOLATILE_KEYS}


def results_path(value: object, output_dir: Path) -> Path:
    """``results_file`` as an absolute path, checked before anything is simulated.

    It must name a ``.jsonl`` file inside the job's output folder (relative names are taken from there;
    subfolders are fine): that folder is the job's, so nothing else on disk can be replaced by a results
    file, and ``ei-report`` finds it. The folder must be writable, tried by taking the file's lock, so that
    an unwritable place fails now instead of after the first replication.
    """
    allowed = f"a file name ending in {RESULTS_SUFFIX} inside the job's output folder {output_dir}"
    if not isinstance(value, str) or not value.strip():
        raise ConfigError(f"results_file={value!r} is invalid: must be {allowed}")
    root = Path(output_dir).resolve()
    path = (root / value).resolve()
    if path.suffix != RESULTS_SUFFIX or not path.is_relative_to(root) or path == root:
        raise ConfigError(f"results_file={value!r} is invalid: must be {allowed}")
    if path.exists() and not path.is_file():
        raise ConfigError(f"results_file={value!r} is invalid: {path} exists and is not a file")
    try:
        with locked(path):
            pass
    except OSError as error:
        raise ConfigError(f"results_file={value!r} cannot be written: {error}") from None
    return path


def same_run(record: dict[str, Any], mine: dict[str, Any], seed: int) -> bool:
    """Whether ``record`` is the replication ``seed`` of the config whose ``comparable`` form is ``mine``."""
    return record.get("seed") == seed and comparable(record.get("config", {})) == mine


def finished_records(path: Path, config: dict[str, Any], seeds: Sequence[int]) -> list[dict[str, Any]]:
    """The records of ``path`` that belong to ``config`` and one of ``seeds``, one per seed, by seed.

    Records of other configs or other seeds stay in the file untouched (two jobs may share a folder; the
    report tells their settings apart). A file with lines that are not records is set aside whole, its
    good records kept (``results_file.load_keeping_good``), so no finished simulation is ever thrown away.
    """
    with locked(path):
        records = load_keeping_good(path, log.warning)
    wanted = set(seeds)
    mine = comparable(config)
    kept: dict[int, dict[str, Any]] = {}
    for record in records:
        seed = record["seed"]
        if seed in wanted and seed not in kept and same_run(record, mine, seed):
            kept[seed] = record
    return [kept[s] for s in sorted(kept)]


def add_record(path: Path, record: dict[str, Any]) -> None:
    """Add one finished replication to ``path`` (``add_records``)."""
    add_records(path, [record])


def add_records(path: Path, new: list[dict[str, Any]]) -> None:
    """Add finished replications to ``path`` in one rewrite, keeping what other writers put there meanwhile.

    Under the file's lock: re-read, add each record unless the same config and seed is already there (two
    identical jobs racing compute the same, deterministic record), rewrite atomically.
    """
    if not new:
        return
    with locked(path):
        records = load_keeping_good(path, log.warning)
        for record in new:
            mine = comparable(record["config"])
            if not any(same_run(r, mine, record["seed"]) for r in records):
                records.append(record)
        records.sort(key=lambda r: r["seed"])
        write_jsonl_atomically(path, records)


def write_error(path: Path, config: dict[str, Any], overrides: list[str], error: BaseException) -> None:
    """Write ``error.json``: the job's overrides, its resolved config, the error and its traceback."""
    report = {
        "overrides": overrides,
        "error": f"{type(error).__name__}: {error}",
        "traceback": "".join(traceback.format_exception(type(error), error, error.__traceback__)),
        "config": config,
    }
    Path(path).write_text(json.dumps(report, indent=2, sort_keys=True) + "\n", encoding="utf-8")
