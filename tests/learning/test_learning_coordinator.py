"""The Coordinator: the reward handed to the learner is EI of the robot's own previous conflict.

A stub learner records its calls and a fake fleet holds the resume times a test sets, so the expected
cost is EI = (resume - previous conflict) / (now - previous conflict), computed here by hand.
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from ei_framework import _kernel
from ei_framework.api import REWARDS, Conflict, Learner, Reflex
from ei_framework.sim.coordinator import Coordinator
from tests.learning.learnkit import FakeFleet, actions


class StubLearner(Learner):
    """Plays a scripted sequence of actions and records every call."""

    Params = None
    plugin_name = "stub"

    def __init__(self, script, n_robots, *, uses_state=False, constant=None):
        super().__init__(None, actions("a", "b", "c"), n_robots, 1, np.random.default_rng(0))
        self.script = list(script)
        self.uses_state = uses_state
        self._constant = constant
        self.calls = []

    @property
    def constant_action(self):
        return self._constant

    def choose(self, robot, state):
        self.calls.append(("choose", robot, state))
        return self.script.pop(0)

    def update(self, robot, action, cost, state, next_state):
        self.calls.append(("update", robot, action, cost, state, next_state))


class RecordingMethod:
    """A coordination method that records its conflicts and, if ``installs``, starts a drive."""

    def __init__(self, fleet, installs, reflex=None):
        self.fleet = fleet
        self.installs = installs
        self._reflex = reflex
        self.conflicts = []

    def reflex(self, trigger):
        return self._reflex

    def respond(self, conflict):
        self.conflicts.append(conflict)
        if self.installs:
            self.fleet.manoeuvre_kinds[conflict.robot] = _kernel.MANOEUVRE_DRIVE


def make(script, robots=2, installs=(True, False, True), **stub):
    fleet = FakeFleet(robots)
    methods = [RecordingMethod(fleet, i) for i in installs]
    learner = StubLearner(script, robots, **stub)
    ei = REWARDS.get("ei")(REWARDS.get("ei").Params())
    features = [SimpleNamespace(size=5, observe=lambda robot, view: view.cell[robot])]
    view = SimpleNamespace(cell=[0] * robots)
    return Coordinator(methods, learner, ei, features, view, fleet, trace=True), fleet, methods, learner, view


def conflict(t, robot):
    return Conflict(t, robot, _kernel.CONFLICT, _kernel.ROBOT, 1 - robot)


def finish(fleet, robot, t):
    """The kernel ends the robot's manoeuvre at ``t`` and its task resumes."""
    fleet.last_resume_time[robot] = t
    fleet.manoeuvre_kinds[robot] = _kernel.MANOEUVRE_NONE


def test_reward_is_ei_of_the_previous_conflict_and_goes_to_the_previous_action():
    c, fleet, _, learner, _ = make([0, 2, 2, 0])
    c.on_conflict(conflict(1.0, 0))
    assert [call[0] for call in learner.calls] == ["choose"], "first conflict: nothing to reward yet"
    finish(fleet, 0, 1.5)
    c.on_conflict(conflict(3.5, 0))  # active 0.5 s, passive 2.0 s
    finish(fleet, 0, 4.5)
    c.on_conflict(conflict(5.5, 0))  # active 1.0 s, passive 1.0 s
    finish(fleet, 0, 5.5)
    c.on_conflict(conflict(5.5, 0))  # instant answer, instant new conflict: EI 1
    updates = [call for call in learner.calls if call[0] == "update"]
    assert [(u[2], pytest.approx(u[3])) for u in updates] == [(0, 0.2), (2, 0.5), (2, 1.0)]
    assert c.costs == pytest.approx([0.2, 0.5, 1.0])
    assert c.decision_actions == [0, 2, 2, 0]
    assert c.decision_times == [1.0, 3.5, 5.5, 5.5]


def test_robots_keep_separate_books():
    c, fleet, _, learner, _ = make([1, 0, 1, 0])
    c.on_conflict(conflict(1.0, 0))
    c.on_conflict(conflict(2.0, 1))  # robot 1's first conflict: no update though robot 0 had one
    assert [call[0] for call in learner.calls] == ["choose", "choose"]
    finish(fleet, 0, 1.0)  # robot 0's answer (a no-op method) ended at once
    finish(fleet, 1, 3.0)
    c.on_conflict(conflict(4.0, 1))  # robot 1: active 1, passive 1
    c.on_conflict(conflict(5.0, 0))  # robot 0: active 0, passive 4
    updates = [call[1:4] for call in learner.calls if call[0] == "update"]
    assert updates == [(1, 0, pytest.approx(0.5)), (0, 1, pytest.approx(0.0))]


def test_the_chosen_method_responds_and_a_silent_one_gets_a_zero_length_proceed():
    c, fleet, methods, _, _ = make([0, 1], installs=(True, False, True))
    first, second = conflict(1.0, 0), conflict(2.0, 1)
    c.on_conflict(first)
    assert methods[0].conflicts == [first] and not methods[1].conflicts
    assert fleet.proceeds == [], "a method that installed a manoeuvre gets no proceed on top"
    c.on_conflict(second)
    assert methods[1].conflicts == [second]
    assert fleet.proceeds == [(1, 0.0)]
    assert fleet.manoeuvre_kinds[1] == _kernel.MANOEUVRE_PROCEED
    assert not methods[2].conflicts


def test_state_and_next_state_reach_the_learner():
    c, fleet, _, learner, view = make([0, 1, 0], robots=1, uses_state=True)
    view.cell[0] = 3
    c.on_conflict(conflict(1.0, 0))
    finish(fleet, 0, 2.0)
    view.cell[0] = 4
    c.on_conflict(conflict(3.0, 0))
    finish(fleet, 0, 3.0)
    c.on_conflict(conflict(4.0, 0))
    assert learner.calls == [
        ("choose", 0, 3),
        ("update", 0, 0, pytest.approx(0.5), 3, 4),
        ("choose", 0, 4),
        ("update", 0, 1, pytest.approx(0.0), 4, 4),
        ("choose", 0, 4),
    ]


def test_a_stateless_learner_is_given_state_zero():
    c, fleet, _, learner, view = make([0, 0], robots=1, uses_state=False)
    view.cell[0] = 3
    c.on_conflict(conflict(1.0, 0))
    finish(fleet, 0, 2.0)
    c.on_conflict(conflict(3.0, 0))
    assert learner.calls[0] == ("choose", 0, 0)
    assert learner.calls[1][4:] == (0, 0)


def test_constant_learner_with_a_reflex_method_hands_conflicts_to_the_kernel():
    fleet = FakeFleet(2)
    reflex = Reflex(_kernel.REFLEX_HOLD, duration_s=0.2)
    methods = [RecordingMethod(fleet, True), RecordingMethod(fleet, True, reflex=reflex)]
    ei = REWARDS.get("ei")(REWARDS.get("ei").Params())
    c = Coordinator(methods, StubLearner([], 2, constant=1), ei, [], None, fleet)
    assert c.reflex_action == 1
    assert sorted(r[1] for r in fleet.reflexes) == sorted([_kernel.CONFLICT, _kernel.BLOCKED])
    assert all(r[0] == -1 and r[2] == reflex for r in fleet.reflexes)

    fleet = FakeFleet(2)
    methods = [RecordingMethod(fleet, True), RecordingMethod(fleet, True, reflex=reflex)]
    c = Coordinator(methods, StubLearner([], 2, constant=None), ei, [], None, fleet)
    assert c.reflex_action is None, "a varying choice must pass every conflict through Python"
    assert all(r[2] == Reflex(_kernel.REFLEX_ASK) for r in fleet.reflexes)
