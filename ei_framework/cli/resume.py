"""Resuming a job: which replications its results file already holds, and a failed job's error report.

A sweep re-run with the same command lands every job in the same folder (the experiment configs name the
folder after the job's overrides). A record counts as finished when its resolved config equals the job's
config up to the keys that do not change a replication's result (how many seeds the job has, how many
processes run them, rendering, the results file name) and its seed is one the job asks for.
"""

from __future__ import annotations

import json
import traceback
from pathlib import Path
from typing import Any

from ei_framework.results_file import read_jsonl, write_jsonl_atomically

# Keys of the job config that do not change any single replication's record.
VOLATILE_KEYS = frozenset({"replications", "jobs", "render", "results_file", "seed"})


def comparable(config: dict[str, Any]) -> dict[str, Any]:
    """The config as it reads back from JSON, without the volatile keys."""
    plain = json.loads(json.dumps(config, sort_keys=True))
    return {k: v for k, v in plain.items() if k not in VOLATILE_KEYS}


def finished_records(path: Path, config: dict[str, Any], seeds: list[int]) -> list[dict[str, Any]]:
    """The records of ``path`` that belong to ``config`` and one of ``seeds``, one per seed, by seed.

    If the file holds anything else (another config, other seeds, a torn file), it is kept beside as
    ``<name>.old`` before the job rewrites ``path``, so no finished simulation is ever thrown away.
    """
    path = Path(path)
    if not path.is_file():
        return []
    try:
        records = read_jsonl(path)
    except (OSError, json.JSONDecodeError):
        records = []
    wanted = set(seeds)
    mine = comparable(config)
    kept: dict[int, dict[str, Any]] = {}
    for record in records:
        seed = record.get("seed")
        if seed in wanted and seed not in kept and comparable(record.get("config", {})) == mine:
            kept[seed] = record
    if len(kept) != len(records):
        old = path.with_name(path.name + ".old")
        path.replace(old)
        print(f"ei-run: {path} held other runs; moved to {old}")
        write_jsonl_atomically(path, [kept[s] for s in sorted(kept)])
    return [kept[s] for s in sorted(kept)]


def write_error(path: Path, config: dict[str, Any], overrides: list[str], error: BaseException) -> None:
    """Write ``error.json``: the job's overrides, its resolved config, the error and its traceback."""
    report = {
        "overrides": overrides,
        "error": f"{type(error).__name__}: {error}",
        "traceback": "".join(traceback.format_exception(type(error), error, error.__traceback__)),
        "config": config,
    }
    Path(path).write_text(json.dumps(report, indent=2, sort_keys=True) + "\n", encoding="utf-8")
