"""The very first step: every robot asks for a task before any word exists, so every robot roams.

In the reference a step runs the robots first and the word and letter managers after them, and a
robot with an empty state queue asks for a task from inside its own update. At t = 0 no station has a
word or a bundle yet, so every first task is the get-out-of-the-way move; only then do the managers fill
the stations. The expectations below are counted from the reference's capacities, not from our code.
"""

from __future__ import annotations

import pytest

from ei_framework.api import Roam
from ei_framework.sim.simulation import Simulation
from tests.sim.simkit import make_spec

DT = 1.0 / 60.0


@pytest.mark.parametrize(
    ("robots", "seed", "allocator"), [(20, 0, "simple"), (60, 3, "simple"), (20, 1, "greedy")]
)
def test_every_first_task_is_a_roam_and_the_stations_fill_after(robots, seed, allocator):
    sim = Simulation(make_spec(robots=robots, seed=seed, allocator=allocator, duration_s=DT, window_s=DT))
    warehouse = sim.warehouse
    assert all(s.n_words == 0 for s in warehouse.word_stations)  # nothing assigned before the run

    summary = sim.run()

    assert summary["kernel_steps"] == 1
    tasks = sim.executor.tasks
    assert len(tasks) == robots and all(isinstance(task, Roam) for task in tasks)
    assert not sim.state.bucket_busy.any()  # no bucket claimed
    # The managers ran after the robots: 7 stations x 7 words, 3 stations x 7 bundles, and no request
    # or bundle taken by a robot.
    assert [s.n_words for s in warehouse.word_stations] == [7] * 7
    letters_of_words = sum(len(word) for s in warehouse.word_stations for word in s.words)
    assert len(warehouse.word_manager.open_requests) == letters_of_words
    assert [s.n_bundles for s in warehouse.letter_stations] == [7] * 3
    assert len(warehouse.letter_manager.available) == 21
