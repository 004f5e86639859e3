"""PettingZoo's own checks on the environment: ``api_test``, the seed test, and the end of a run."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("pettingzoo")

from pettingzoo.test import api_test, seed_test

from ei_framework.env import env, raw_env

SHORT = ["robots=6", "actions=paper_base", "duration=30", "window=10"]


def test_api_test_over_whole_runs():
    # 1000 cycles of 6 robots outlast a 30-s run, so the play test also sees every robot truncated,
    # stepped with None and retired; the second reset's run is checked too.
    api_test(env(SHORT), num_cycles=1000)


def test_api_test_with_state_features_and_walls_in_the_cone():
    api_test(env([*SHORT, "state=[position,heading,task]", "motion.conflict_walls=true"]), num_cycles=200)


def test_seed_test():
    seed_test(lambda: env(SHORT), num_cycles=200)


def test_a_run_ends_with_every_robot_truncated_and_retired():
    warehouse = raw_env(SHORT)
    warehouse.reset(seed=0)
    decided = 0
    finished = []
    for agent in warehouse.agent_iter():
        _, reward, terminated, truncated, _ = warehouse.last(observe=False)
        assert not terminated
        if truncated:
            assert reward == 0.0  # the last choice of each robot is cut by the run's end: no reward
            finished.append(agent)
            warehouse.step(None)
        else:
            decided += 1
            warehouse.step(0)
    assert sorted(finished) == sorted(warehouse.possible_agents)  # each exactly once
    assert warehouse.agents == []
    summary = warehouse.summary()
    assert summary["python_decisions"] == summary["conflicts"] == decided
    assert summary["sim_seconds"] == pytest.approx(30.0, abs=1e-6)
    assert "final_greedy" not in summary["learning"]


def test_seeds_follow_the_framework():
    warehouse = raw_env([*SHORT, "seed=4"])
    warehouse.reset()
    assert warehouse.episode_seed == 4
    warehouse.reset()
    assert warehouse.episode_seed == 5  # as replication 1 of ei-run seed=4
    warehouse.reset(seed=11)
    assert warehouse.episode_seed == 11
    warehouse.reset()
    assert warehouse.episode_seed == 12
    with pytest.raises(ValueError, match=r"seed=-1 is invalid"):
        warehouse.reset(seed=-1)


def test_summary_before_the_end_is_refused():
    warehouse = raw_env(SHORT)
    with pytest.raises(RuntimeError, match="reset"):
        warehouse.summary()
    warehouse.reset()
    with pytest.raises(RuntimeError, match="not finished"):
        warehouse.summary()


def test_invalid_actions_are_refused_naming_the_set():
    warehouse = raw_env(SHORT)
    warehouse.reset()
    for bad in (5, -1, 1.0, True, None):
        with pytest.raises(ValueError, match=r"must be an integer in \[0, 5\) \(original, best_evade"):
            warehouse.step(bad)
    warehouse.step(np.int64(4))  # numpy integers are actions too


def test_render_returns_the_renderers_rgb_picture():
    warehouse = env(SHORT, render_mode="rgb_array")
    warehouse.reset(seed=0)
    picture = warehouse.render()
    assert picture.dtype == np.uint8 and picture.shape == (720, 480, 3)
    # The picture shows something: the map's frame and robots are dark, the background white.
    assert picture.min() < 50 and picture.max() == 255
    with pytest.raises(ValueError, match="render_mode='human' is invalid"):
        raw_env(SHORT, render_mode="human")
