"""Every experiment config composes, sweeps the paper's robot counts and lines, and every line is valid."""

from __future__ import annotations

import pytest
from hydra import compose, initialize_config_dir
from omegaconf import OmegaConf

from ei_framework.cli.conf_dir import conf_dir
from ei_framework.cli.run_config import specs_from_config
from tests.experiments.expkit import FIGURES, LINES, PAPER_ROBOTS


@pytest.fixture(scope="module")
def hydra_conf():
    with initialize_config_dir(config_dir=str(conf_dir()), version_base="1.3"):
        yield


def _compose(overrides):
    return compose("config", overrides=overrides, return_hydra_config=True)


def _sweep(cfg):
    return {k: str(v).split(",") for k, v in cfg.hydra.sweeper.params.items()}


@pytest.mark.parametrize("figure", sorted(FIGURES))
def test_figure_sweeps_the_paper_lines_and_robots(hydra_conf, figure):
    lines, replications = FIGURES[figure]
    cfg = _compose([f"+experiment={figure}"])
    sweep = _sweep(cfg)
    assert sweep["line"] == lines
    assert [int(r) for r in sweep["robots"]] == PAPER_ROBOTS
    assert (cfg.duration, cfg.window, cfg.replications) == (600.0, 300.0, replications)
    assert cfg.hydra.mode.name == "MULTIRUN"
    assert cfg.hydra.sweep.dir == f"multirun/{figure}"
    assert "progress" in cfg.hydra.callbacks


@pytest.mark.parametrize("figure", sorted(FIGURES))
def test_the_greedy_world_runs_every_figure_into_its_own_folder_with_its_own_settings(hydra_conf, figure):
    lines, replications = FIGURES[figure]
    cfg = _compose([f"+experiment={figure}", "world=greedy"])
    assert cfg.hydra.sweep.dir == f"multirun/{figure}_greedy"
    assert _sweep(cfg)["line"] == lines
    assert (cfg.duration, cfg.window, cfg.warmup, cfg.replications) == (600.0, 300.0, 400.0, replications)
    for line in lines:
        cfg = _compose([f"+experiment={figure}", "world=greedy", f"line={line}", "robots=30"])
        assert (cfg.world.layout, cfg.allocator.name, cfg.motion.conflict_commit_s) == (
            "waypoints",
            "greedy_reference",
            "radius",
        )
        job = OmegaConf.masked_copy(cfg, [k for k in cfg if k != "hydra"])
        specs_from_config(OmegaConf.to_container(job, resolve=True))  # every line is valid on this world too


@pytest.mark.parametrize("figure", sorted(FIGURES))
def test_every_line_of_a_figure_composes_to_its_settings(hydra_conf, figure):
    lines, replications = FIGURES[figure]
    for line in lines:
        learner, actions, method, duration_ms, state, gothru = LINES[line]
        cfg = _compose([f"+experiment={figure}", f"line={line}", "robots=30"])
        assert cfg.learner.name == learner, line
        assert cfg.actions.name == actions, line
        assert cfg.method.name == method, line
        assert cfg.method.get("duration_ms") == duration_ms, line
        assert list(cfg.state) == state, line
        assert cfg.world.gothru is gothru, line
        # The paper averaged GoThru over 10 runs, everything else in its figure over the figure's count.
        assert cfg.replications == (10 if line == "gothru_original" else replications), line
        job = OmegaConf.masked_copy(cfg, [k for k in cfg if k != "hydra"])
        plain = OmegaConf.to_container(job, resolve=True)
        specs = specs_from_config(plain)  # validates the whole config, as ei-run would
        assert len(specs) == cfg.replications


def test_command_line_overrides_win_over_the_experiment_and_its_lines(hydra_conf):
    cfg = _compose(["+experiment=fig8", "line=gothru_original", "replications=2", "duration=20", "window=10"])
    assert (cfg.replications, cfg.duration, cfg.window) == (2, 20, 10)


def test_auc_sweeps_every_timed_method_over_the_papers_durations(hydra_conf):
    cfg = _compose(["+experiment=auc"])
    sweep = _sweep(cfg)
    assert sweep["method"] == ["best_evade", "repel", "noise", "aggression"]
    assert [int(d) for d in sweep["method.duration_ms"]] == [20, 100, 200, 500, 1000, 2000]
    assert [int(r) for r in sweep["robots"]] == PAPER_ROBOTS
    for method in sweep["method"]:
        point = _compose(["+experiment=auc", f"method={method}", "method.duration_ms=1000"])
        assert (point.method.name, point.method.duration_ms, point.learner.name) == (method, 1000, "fixed")


def test_every_line_file_is_used_by_some_figure():
    names = {p.stem for p in (conf_dir() / "line").glob("*.yaml")}
    used = {line for lines, _ in FIGURES.values() for line in lines}
    assert names == set(LINES) == used
