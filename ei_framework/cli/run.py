"""``ei-run``: one Hydra job = one configuration, simulated for ``replications`` seeds.

Examples: ``ei-run``, ``ei-run robots=60 seed=3``, ``ei-run world.gothru=true``, ``ei-run -m robots=10,20``.
Each job writes ``results.jsonl`` (one record per replication, rewritten atomically after each one) in its
Hydra output directory and logs a short summary (on the console and in the job's ``run.log``). The job's
return value, for a sweeper such as Optuna's, is the mean of ``letters_placed_window`` over its replications.
A sweep with any failed job exits with status 1 once every job has run (``ei_framework.report.progress``).
"""

from __future__ import annotations

import logging
import math
import statistics
import sys
from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import Any

import hydra
from hydra.core.hydra_config import HydraConfig
from hydra.types import RunMode
from omegaconf import DictConfig, OmegaConf

from ei_framework.api import ConfigError, PluginError
from ei_framework.cli.conf_dir import conf_dir
from ei_framework.cli.job_progress import replication_progress
from ei_framework.cli.pool import pooled
from ei_framework.cli.resume import add_record, add_records, finished_records, results_path, write_error
from ei_framework.cli.run_cache import RunCache, cache_dir
from ei_framework.cli.run_config import specs_from_config
from ei_framework.cli.summary import format_summary
from ei_framework.cli.sweep_dirs import register as register_sweep_dir_resolver
from ei_framework.cli.target_guard import refuse_project_targets
from ei_framework.report import progress
from ei_framework.sim.run_spec import RunSpec

register_sweep_dir_resolver()  # before Hydra composes: the experiment configs name job folders with it
log = logging.getLogger("ei_framework.run")
SWEEP_FAILED_STATUS = 1


def run_one(spec: RunSpec) -> dict[str, Any]:
    """Simulate one replication (module-level so that a process pool can pickle it)."""
    from ei_framework.sim.simulation import Simulation

    return Simulation(spec).run()


def _render(spec: RunSpec, kind: str) -> dict[str, Any]:
    """Run the first replication with pictures: the final state (png) or an animation of the run (gif)."""
    from ei_framework.render import FrameRecorder, render_gif, render_png  # matplotlib only when asked
    from ei_framework.sim.simulation import Simulation

    sim = Simulation(spec)
    if kind == "gif":
        recorder = FrameRecorder.spread_over(spec.end_s, max_frames=120)
        record = sim.run(observer=recorder)
        render_gif(recorder.frames, Path("run.gif"))
    else:
        record = sim.run()
    render_png(sim, Path("final.png"))
    return record


def _results(specs: Sequence[RunSpec], jobs: int, render: str) -> Iterator[dict[str, Any]]:
    """The records of ``specs`` in order, the first rendered if asked, on ``jobs`` processes."""
    if render != "none":
        yield _render(specs[0], render)
        specs = specs[1:]
    if jobs == 1 or len(specs) <= 1:
        for spec in specs:
            yield run_one(spec)
        return
    yield from pooled(run_one, specs, min(jobs, len(specs)))


def run_job(
    cfg: dict[str, Any], output_dir: Path | None = None, launch_dir: Path | None = None
) -> list[dict[str, Any]]:
    """Validate, simulate the replications not yet in the results file, write after each one, summarise.

    Replications already in ``results_file`` for the same config (see ``resume``) are kept, not re-run;
    with ``run_cache`` set, those another job already simulated are read from there (``run_cache``).
    ``output_dir`` is the job's folder (default: the working directory, where Hydra puts the job); the
    results file must lie inside it, and is checked before the first replication starts. ``launch_dir`` is
    where relative ``run_cache`` paths start (default: the working directory).
    """
    specs = specs_from_config(cfg)
    path = results_path(cfg["results_file"], Path.cwd() if output_dir is None else output_dir)
    folder = cache_dir(cfg["run_cache"], Path.cwd() if launch_dir is None else launch_dir)
    cache = None if folder is None else RunCache(folder)
    records = finished_records(path, cfg, specs.seeds)
    done = {record["seed"] for record in records}
    if cache is not None:
        # A rendered replication is simulated again: its pictures need the run.
        rendered = specs[0].seed if cfg["render"] != "none" else None
        wanted = [seed for seed in specs.seeds if seed not in done and seed != rendered]
        reused = [r for r in (cache.get(cfg, seed) for seed in wanted) if r is not None]
        if reused:
            add_records(path, reused)
            records.extend(reused)
            done.update(r["seed"] for r in reused)
            log.info("ei-run: %d replications read from the run cache %s", len(reused), folder)
    todo = specs.without_seeds(done)
    if not todo:
        log.info("ei-run: already done: %d replications in %s", len(records), path)
    elif records:
        log.info("ei-run: resuming: %d replications done, running %d more", len(records), len(todo))
    render = cfg["render"] if todo and todo[0].seed == specs[0].seed else "none"
    for record in replication_progress(_results(todo, cfg["jobs"], render), len(todo)):
        add_record(path, record)
        if cache is not None:
            cache.put(record)
        records.append(record)
    records.sort(key=lambda r: r["seed"])
    log.info("%s", format_summary(records))
    log.info("  results: %s", path)
    if render != "none":
        pictures = [Path("final.png")] + ([Path("run.gif")] if render == "gif" else [])
        log.info("  pictures: %s", ", ".join(str(p.resolve()) for p in pictures))
    return records


def objective(records: list[dict[str, Any]]) -> float:
    """The job's value for a sweeper: mean letters placed in the measurement window over the replications.

    Hydra hands a task function's return value to the sweeper; the Optuna sweeper maximises it
    (``conf/experiment/tune_duration.yaml``). NaN for a job without records, so that Optuna marks the
    trial failed and goes on, as the other sweeps do with a failed job.
    """
    if not records:
        return math.nan
    return statistics.fmean(record["letters_placed_window"] for record in records)


@hydra.main(version_base="1.3", config_path=str(conf_dir()), config_name="config")
def _hydra_main(cfg: DictConfig) -> float:
    plain = OmegaConf.to_container(cfg, resolve=True)
    assert isinstance(plain, dict)
    config = {str(k): v for k, v in plain.items()}
    hydra_config = HydraConfig.get()
    sweeping = hydra_config.mode == RunMode.MULTIRUN
    output_dir = Path(hydra_config.runtime.output_dir)
    sweep_dir = Path(hydra_config.runtime.cwd) / hydra_config.sweep.dir  # relative to where ei-run started
    if sweeping and not output_dir.resolve().is_relative_to(sweep_dir.resolve()):
        # A hand-set hydra.sweep.subdir that climbs out: write nothing there (not even error.json).
        print(
            f"ei-run: job folder {output_dir} is outside the sweep folder {hydra_config.sweep.dir}; "
            "nothing run (check hydra.sweep.subdir)",
            file=sys.stderr,
        )
        raise SystemExit(2)
    try:
        records = run_job(config, output_dir, Path(hydra_config.runtime.cwd))
        Path("error.json").unlink(missing_ok=True)  # a re-run that succeeds clears an earlier failure
        return objective(records)
    except (ConfigError, PluginError) as error:
        log.error("ei-run: configuration error: %s", error)
        if not sweeping:
            sys.exit(2)
        write_error(Path("error.json"), config, list(HydraConfig.get().overrides.task), error)
    except Exception as error:
        if not sweeping:
            raise
        # In a sweep one failed job must not stop the others: report it beside its results and go on.
        write_error(Path("error.json"), config, list(HydraConfig.get().overrides.task), error)
        log.error("ei-run: job failed (%s); details in %s", error, Path("error.json").resolve())
    return objective([])


def main() -> None:
    """Console-script entry point: a sweep with failed jobs exits non-zero after all of them have run."""
    try:
        refuse_project_targets(sys.argv[1:])
    except ConfigError as error:
        print(f"ei-run: configuration error: {error}", file=sys.stderr)
        sys.exit(2)
    progress.FAILED_JOBS.clear()
    _hydra_main()
    if progress.FAILED_JOBS:
        sys.exit(SWEEP_FAILED_STATUS)


if __name__ == "__main__":
    main()
