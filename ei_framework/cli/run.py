"""``ei-run``: one Hydra job = one configuration, simulated for ``replications`` seeds.

Examples: ``ei-run``, ``ei-run robots=60 seed=3``, ``ei-run world.gothru=true``, ``ei-run -m robots=10,20,40``.
Each job writes ``results.jsonl`` (one record per replication, rewritten atomically after each one) in its
Hydra output directory and prints a short summary.
"""

from __future__ import annotations

import os

# One simulation per core: BLAS threads only spin against the other replications.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import sys  # noqa: E402
from collections.abc import Iterator  # noqa: E402
from concurrent.futures import ProcessPoolExecutor  # noqa: E402
from pathlib import Path  # noqa: E402
from typing import Any  # noqa: E402

import hydra  # noqa: E402
from omegaconf import DictConfig, OmegaConf  # noqa: E402

from ei_framework.api import ConfigError, PluginError  # noqa: E402
from ei_framework.cli.conf_dir import conf_dir  # noqa: E402
from ei_framework.cli.run_config import specs_from_config  # noqa: E402
from ei_framework.cli.summary import format_summary  # noqa: E402
from ei_framework.results_file import write_jsonl_atomically  # noqa: E402
from ei_framework.sim.run_spec import RunSpec  # noqa: E402


def run_one(spec: RunSpec) -> dict[str, Any]:
    """Simulate one replication (module-level so that a process pool can pickle it)."""
    from ei_framework.sim.simulation import Simulation

    return Simulation(spec).run()


def _render(spec: RunSpec, kind: str) -> dict[str, Any]:
    from ei_framework.render import record_gif, render_png  # imported only when asked: matplotlib is slow
    from ei_framework.sim.simulation import Simulation

    sim = Simulation(spec)
    if kind == "gif":
        record = record_gif(sim, Path("run.gif"))
    else:
        record = sim.run()
        render_png(sim, Path("final.png"))
    return record


def _results(specs: list[RunSpec], jobs: int, render: str) -> Iterator[dict[str, Any]]:
    if render != "none":
        yield _render(specs[0], render)
        specs = specs[1:]
    if jobs == 1 or len(specs) <= 1:
        for spec in specs:
            yield run_one(spec)
        return
    with ProcessPoolExecutor(max_workers=min(jobs, len(specs))) as pool:
        yield from pool.map(run_one, specs)


def run_job(cfg: dict[str, Any]) -> list[dict[str, Any]]:
    """Validate, simulate every replication, write results after each one, print the summary."""
    specs = specs_from_config(cfg)
    path = Path(cfg["results_file"])
    records: list[dict[str, Any]] = []
    for record in _results(specs, cfg["jobs"], cfg["render"]):
        records.append(record)
        write_jsonl_atomically(path, records)
    print(format_summary(records))
    print(f"  results: {path.resolve()}")
    return records


@hydra.main(version_base="1.3", config_path=str(conf_dir()), config_name="config")
def _hydra_main(cfg: DictConfig) -> None:
    plain = OmegaConf.to_container(cfg, resolve=True)
    assert isinstance(plain, dict)
    try:
        run_job({str(k): v for k, v in plain.items()})
    except (ConfigError, PluginError) as error:
        print(f"ei-run: configuration error: {error}", file=sys.stderr)
        sys.exit(2)


def main() -> None:
    """Console-script entry point."""
    _hydra_main()


if __name__ == "__main__":
    main()
