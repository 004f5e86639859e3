"""A Hydra callback that prints sweep progress (jobs done / total, time left) and, at the end, failed jobs.

Registered by the experiment configs (``hydra.callbacks.progress``). Launchers such as joblib run jobs in
worker processes, so the callback keeps its state in a file in the sweep directory rather than in memory:
``on_multirun_start`` (main process) writes the total and the start time, every ``on_job_end`` (any process)
appends one line and counts the lines.
"""

from __future__ import annotations

import itertools
import json
import os
import time
from pathlib import Path
from typing import Any

from hydra.core.override_parser.overrides_parser import OverridesParser
from hydra.experimental.callback import Callback
from hydra.types import RunMode
from omegaconf import DictConfig

PROGRESS_FILE = ".progress.jsonl"


def sweep_size(config: DictConfig) -> int:
    """Number of jobs of the sweep: the product of the sweep lengths, command line over sweeper params."""
    params = [f"{k}={v}" for k, v in (config.hydra.sweeper.get("params") or {}).items()]
    overrides = OverridesParser.create().parse_overrides([*params, *config.hydra.overrides.task])
    lengths: dict[str, int] = {}
    for override in overrides:
        key = override.get_key_element()
        lengths[key] = len(list(override.sweep_string_iterator())) if override.is_sweep_override() else 1
    return len(list(itertools.product(*(range(n) for n in lengths.values()))))


def format_duration(seconds: float) -> str:
    """``1h02m``, ``3m20s`` or ``12s``."""
    seconds = max(0, round(seconds))
    hours, rest = divmod(seconds, 3600)
    minutes, secs = divmod(rest, 60)
    if hours:
        return f"{hours}h{minutes:02d}m"
    return f"{minutes}m{secs:02d}s" if minutes else f"{secs}s"


class SweepProgress(Callback):
    """Prints ``sweep: 12/70 jobs done, 1m05s elapsed, about 5m14s left`` after every job."""

    def on_multirun_start(self, config: DictConfig, **kwargs: Any) -> None:
        """Record the sweep's size and start time (a rerun starts a fresh count)."""
        path = Path(config.hydra.sweep.dir) / PROGRESS_FILE
        path.parent.mkdir(parents=True, exist_ok=True)
        total = sweep_size(config)
        path.write_text(json.dumps({"total": total, "start": time.time()}) + "\n", encoding="utf-8")
        print(f"sweep: {total} jobs into {path.parent}", flush=True)

    def on_job_end(self, config: DictConfig, job_return: Any, **kwargs: Any) -> None:
        """Count this job and print the progress line."""
        # The job has changed into its own folder by now; the sweep folder is relative to the start folder.
        path = Path(config.hydra.runtime.cwd) / config.hydra.sweep.dir / PROGRESS_FILE
        if config.hydra.mode != RunMode.MULTIRUN or not path.is_file():  # a single run, not a sweep
            return
        # One short O_APPEND write per job: atomic, so concurrent workers never interleave lines.
        fd = os.open(path, os.O_WRONLY | os.O_APPEND)
        try:
            os.write(fd, (json.dumps({"job": config.hydra.job.num, "end": time.time()}) + "\n").encode())
        finally:
            os.close(fd)
        lines = path.read_text(encoding="utf-8").splitlines()
        head = json.loads(lines[0])
        # Distinct job numbers, not lines: two identical sweeps into one folder run the same jobs and
        # both append, which counted 28 of 14 jobs done.
        done = len({json.loads(line)["job"] for line in lines[1:]})
        elapsed = time.time() - head["start"]
        left = elapsed / done * (head["total"] - done)
        print(
            f"sweep: {done}/{head['total']} jobs done, {format_duration(elapsed)} elapsed, "
            f"about {format_duration(left)} left",
            flush=True,
        )

    def on_multirun_end(self, config: DictConfig, **kwargs: Any) -> None:
        """List the jobs that failed (each left an ``error.json`` in its folder)."""
        errors = sorted(Path(config.hydra.sweep.dir).glob("**/error.json"))
        if not errors:
            print("sweep: all jobs finished without error", flush=True)
            return
        print(f"sweep: {len(errors)} job(s) FAILED:", flush=True)
        for path in errors:
            error = json.loads(path.read_text(encoding="utf-8"))
            print(f"  {path.parent}: {error['error']}", flush=True)
