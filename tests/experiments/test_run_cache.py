"""The run cache: a replication another job simulated is read, not simulated, and only for the same run.

Jobs run in process (``run_job``) with tiny durations; ``run_one`` is counted or refused where a test must
show what was simulated. The expectations are independent of the cache: a cached record must equal what a
fresh simulation of the same config and seed gives.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from hydra import compose, initialize_config_dir
from omegaconf import OmegaConf

from ei_framework import run_api
from ei_framework.api import ConfigError
from ei_framework.cli import run as run_module
from ei_framework.cli.conf_dir import conf_dir
from ei_framework.cli.resume import comparable
from ei_framework.cli.run_cache import RunCache
from tests.experiments.test_results_file_safety import forbid_simulation, job_config, run_in


def without_wall_time(records: list[dict]) -> list[dict]:
    return [{k: v for k, v in r.items() if k not in ("wall_seconds", "config")} for r in records]


def count_simulations(monkeypatch) -> list[int]:
    seeds: list[int] = []
    real = run_module.run_one

    def counted(spec):
        seeds.append(spec.seed)
        return real(spec)

    monkeypatch.setattr(run_module, "run_one", counted)
    return seeds


def test_a_second_job_reads_what_the_first_filed_and_it_equals_a_fresh_run(tmp_path, monkeypatch):
    cache = tmp_path / "cache"
    first = run_in(tmp_path / "a", job_config("replications=3", f"run_cache={cache}"))
    assert len(list(cache.glob("*.json"))) == 3
    fresh = run_in(tmp_path / "fresh", job_config("replications=2"))  # no cache: simulated
    forbid_simulation(monkeypatch)
    second = run_in(tmp_path / "b", job_config("replications=2", f"run_cache={cache}"))
    assert without_wall_time(second) == without_wall_time(fresh) == without_wall_time(first[:2])
    assert all(r["config"]["replications"] == 2 for r in second)  # the asking job's config, as it would write
    on_disk = [json.loads(line) for line in (tmp_path / "b" / "results.jsonl").read_text().splitlines()]
    assert without_wall_time(on_disk) == without_wall_time(fresh)


def test_only_the_same_config_seed_and_code_hit(tmp_path, monkeypatch):
    cache = tmp_path / "cache"
    run_in(tmp_path / "a", job_config("replications=2", f"run_cache={cache}"))
    simulated = count_simulations(monkeypatch)
    run_in(tmp_path / "b", job_config("replications=3", f"run_cache={cache}"))  # seeds 0, 1 filed; 2 not
    assert simulated == [2]
    run_in(tmp_path / "c", job_config("replications=1", "robots=5", f"run_cache={cache}"))  # another config
    assert simulated == [2, 0]
    cfg = job_config(f"run_cache={cache}")
    assert RunCache(cache).get(cfg, 0) is not None
    assert RunCache(cache, code="other code").get(cfg, 0) is None  # edited code misses old entries


def test_a_damaged_entry_is_simulated_again_and_replaced(tmp_path, monkeypatch):
    cache = tmp_path / "cache"
    cfg = job_config(f"run_cache={cache}")
    run_in(tmp_path / "a", cfg)
    (entry,) = cache.glob("*.json")
    entry.write_text('{"seed": 0, "config": {}}\n')  # another run's record under this key
    simulated = count_simulations(monkeypatch)
    run_in(tmp_path / "b", cfg)
    assert simulated == [0]
    assert RunCache(cache).get(cfg, 0) is not None


def test_a_job_without_run_cache_neither_reads_nor_files(tmp_path, monkeypatch):
    cache = tmp_path / "cache"
    run_in(tmp_path / "a", job_config(f"run_cache={cache}"))
    simulated = count_simulations(monkeypatch)
    run_in(tmp_path / "b", job_config())
    assert simulated == [0]
    assert len(list(cache.glob("*.json"))) == 1


@pytest.mark.parametrize("value", ["123", "[a,b]", "true"])
def test_a_bad_run_cache_is_refused_before_simulating(tmp_path, monkeypatch, value):
    forbid_simulation(monkeypatch)
    with pytest.raises(ConfigError, match="run_cache"):
        run_in(tmp_path / "a", job_config(f"run_cache={value}"))


def test_a_run_cache_that_is_a_file_is_refused_before_simulating(tmp_path, monkeypatch):
    forbid_simulation(monkeypatch)
    (tmp_path / "taken").write_text("not a folder")
    with pytest.raises(ConfigError, match=r"run_cache=.*not a folder"):
        run_in(tmp_path / "a", job_config(f"run_cache={tmp_path / 'taken'}"))


def test_a_relative_run_cache_starts_where_the_run_was_launched(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    run_api.run(["robots=4", "duration=2", "window=1", "run_cache=shared"], output_dir=tmp_path / "job")
    assert len(list((tmp_path / "shared").glob("*.json"))) == 1
    assert not (tmp_path / "job" / "shared").exists()


def test_the_python_api_without_an_output_dir_refuses_a_run_cache():
    with pytest.raises(ConfigError, match="run_cache"):
        run_api.run(["robots=4", "duration=2", "window=1", "run_cache=somewhere"])


def experiment_job(experiment: str, *overrides: str) -> dict:
    """One job of a paper experiment, composed as its sweep composes it."""
    with initialize_config_dir(version_base="1.3", config_dir=str(conf_dir()), job_name="cache_tests"):
        cfg = compose(config_name="config", overrides=[f"+experiment={experiment}", *overrides])
    plain = OmegaConf.to_container(cfg, resolve=True)
    plain.pop("hydra", None)
    return plain


@pytest.mark.parametrize(
    ("one", "other"),
    [
        (("fig2", "line=original"), ("fig3", "line=original")),
        (("fig2", "line=original"), ("fig6", "line=original")),
        (("fig3", "line=stateless_q_paper_auc"), ("fig4", "line=stateless_q_paper_auc")),
        (("fig3", "line=stateless_q_paper_auc"), ("fig5", "line=stateless_q_paper_auc")),
        (("fig5", "line=hierarchical_q_paper_sweep"), ("fig8", "line=hierarchical_q_paper_sweep")),
        (("fig2", "line=best_evade_20"), ("auc", "method=best_evade", "method.duration_ms=20")),
        (("fig4", "line=best_evade_2000"), ("auc", "method=best_evade", "method.duration_ms=2000")),
        (("fig3", "line=aggression_2000"), ("auc", "method=aggression", "method.duration_ms=2000")),
    ],
)
def test_the_runs_the_paper_figures_share_are_one_cache_entry(one, other):
    """The overlaps the experiment configs' run_cache is for: equal configs, the same cache folder."""
    a = experiment_job(one[0], "robots=30", *one[1:])
    b = experiment_job(other[0], "robots=30", *other[1:])
    assert comparable(a) == comparable(b)
    assert a["run_cache"] == b["run_cache"] == "multirun/run_cache"
    assert a["seed"] == b["seed"]


def test_a_cache_entry_is_one_complete_file(tmp_path):
    cache = tmp_path / "cache"
    run_in(tmp_path / "a", job_config(f"run_cache={cache}"))
    assert [p.name for p in cache.iterdir() if p.name.startswith(".")] == []  # no temporary file left
    (entry,) = cache.glob("*.json")
    assert len(Path(entry).read_text().splitlines()) == 1
