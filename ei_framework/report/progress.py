"""A Hydra callback that prints sweep progress after every job and, at the end, the jobs that failed.

Registered for every multirun in ``conf/config.yaml`` (``hydra.callbacks.progress``). Launchers such as
joblib run jobs in worker processes, so the callback keeps its state in a file in the sweep directory rather
than in memory: ``on_multirun_start`` (main process) writes the total and the start time, every
``on_job_end`` (any process) appends one line -- the job's number, its folder, whether it failed -- and
counts the lines. ``on_multirun_end`` (main process again) lists this sweep's failed jobs and leaves their
number in :data:`FAILED_JOBS`, which ``ei-run`` turns into its exit status.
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
from tqdm import tqdm

PROGRESS_FILE = ".progress.jsonl"
ERROR_FILE = "error.json"
# tqdm formats the count and the time estimate; the words stay ours so that logs read as sentences.
SWEEP_FORMAT = "sweep: {n_fmt}/{total_fmt} jobs done{postfix} [{elapsed} elapsed, about {remaining} left]"
OPEN_FORMAT = "sweep: {n_fmt} jobs done{postfix} [{elapsed} elapsed]"

FAILED_JOBS: list[str] = []
"""Folders of the failed jobs of the last multirun in this process (set by ``on_multirun_end``)."""


def sweep_size(config: DictConfig) -> int | None:
    """Number of jobs of the sweep, or None when it cannot be known before it runs.

    A sweeper that runs trials (Optuna's) says how many (``n_trials``); otherwise it is the product of the
    sweep lengths, command line over sweeper params. An interval sweep has no count of its own.
    """
    trials = config.hydra.sweeper.get("n_trials")
    if isinstance(trials, int):
        return trials
    params = [f"{k}={v}" for k, v in (config.hydra.sweeper.get("params") or {}).items()]
    overrides = OverridesParser.create().parse_overrides([*params, *config.hydra.overrides.task])
    lengths: dict[str, int] = {}
    for override in overrides:
        if override.is_sweep_override() and not (override.is_choice_sweep() or override.is_range_sweep()):
            return None
        key = override.get_key_element()
        lengths[key] = len(list(override.sweep_string_iterator())) if override.is_sweep_override() else 1
    return len(list(itertools.product(*(range(n) for n in lengths.values()))))


def progress_line(done: int, total: int | None, elapsed_s: float, failed: int = 0) -> str:
    """``sweep: 12/70 jobs done [01:05 elapsed, about 05:14 left]``, with ``, 1 FAILED`` when jobs failed.

    The estimate assumes the remaining jobs cost what the finished ones did; without a total there is
    none (``sweep: 12 jobs done [01:05 elapsed]``).
    """
    postfix = f"{failed} FAILED" if failed else None
    if total is None:
        return tqdm.format_meter(done, None, elapsed_s, bar_format=OPEN_FORMAT, postfix=postfix)
    return tqdm.format_meter(done, total, elapsed_s, bar_format=SWEEP_FORMAT, postfix=postfix)


def _sweep_file(config: DictConfig) -> Path:
    # A job has changed into its own folder by now; the sweep folder is relative to the start folder.
    return Path(config.hydra.runtime.cwd) / config.hydra.sweep.dir / PROGRESS_FILE


def _read(path: Path) -> tuple[dict[str, Any], list[dict[str, Any]]]:
    head, *entries = (json.loads(line) for line in path.read_text(encoding="utf-8").splitlines())
    # One entry per job folder, the latest: two identical sweeps into one folder run the same jobs and
    # both append, which counted 28 of 14 jobs done.
    jobs = {entry["dir"]: entry for entry in entries}
    return head, list(jobs.values())


class SweepProgress(Callback):
    """Prints ``sweep: 12/70 jobs done [...]`` after every job and a summary of the failed ones at the end."""

    def on_multirun_start(self, config: DictConfig, **kwargs: Any) -> None:
        """Record the sweep's size and start time (a rerun starts a fresh count)."""
        FAILED_JOBS.clear()
        path = _sweep_file(config)
        path.parent.mkdir(parents=True, exist_ok=True)
        total = sweep_size(config)
        path.write_text(json.dumps({"total": total, "start": time.time()}) + "\n", encoding="utf-8")
        print(f"sweep: {'an open number of' if total is None else total} jobs into {path.parent}", flush=True)

    def on_job_end(self, config: DictConfig, job_return: Any, **kwargs: Any) -> None:
        """Count this job (failed if it left an ``error.json`` or raised) and print the progress line."""
        path = _sweep_file(config)
        if config.hydra.mode != RunMode.MULTIRUN or not path.is_file():  # a single run, not a sweep
            return
        folder = Path(config.hydra.runtime.output_dir)
        raised = getattr(getattr(job_return, "status", None), "name", "") == "FAILED"
        failed = raised or (folder / ERROR_FILE).is_file()
        entry = {"job": config.hydra.job.num, "dir": str(folder), "failed": failed, "end": time.time()}
        # One short O_APPEND write per job: atomic, so concurrent workers never interleave lines.
        fd = os.open(path, os.O_WRONLY | os.O_APPEND)
        try:
            os.write(fd, (json.dumps(entry) + "\n").encode())
        finally:
            os.close(fd)
        head, jobs = _read(path)
        failures = sum(job["failed"] for job in jobs)
        print(progress_line(len(jobs), head["total"], time.time() - head["start"], failures), flush=True)

    def on_multirun_end(self, config: DictConfig, **kwargs: Any) -> None:
        """List this sweep's failed jobs with their errors; ``ei-run`` then exits non-zero."""
        path = _sweep_file(config)
        jobs = _read(path)[1] if path.is_file() else []
        FAILED_JOBS[:] = [job["dir"] for job in jobs if job["failed"]]
        if not FAILED_JOBS:
            print(f"sweep: all {len(jobs)} jobs finished without error", flush=True)
            return
        print(f"sweep: {len(FAILED_JOBS)} of {len(jobs)} job(s) FAILED:", flush=True)
        for folder in FAILED_JOBS:
            error_file = Path(folder) / ERROR_FILE
            if error_file.is_file():
                reason = json.loads(error_file.read_text(encoding="utf-8"))["error"]
            else:
                reason = "raised an exception (see its run.log)"
            print(f"  {folder}: {reason}", flush=True)
