"""One simulation run: wire world, kernel and plugins together, then react to kernel events until the end.

The loop below is the whole of Python's share of the time step: it asks the kernel to advance to the next
moment Python cares about (a station finishing, the measurement window opening, a log drain) and handles
the events the kernel stops for. Python never touches a robot between its events.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Iterator
from typing import Any

import numpy as np
import numpy.typing as npt

from ei_framework import _kernel
from ei_framework.api import (
    ALLOCATORS,
    LEARNERS,
    METHODS,
    REWARDS,
    STATE_FEATURES,
    ActionSet,
    AllocatorView,
    ConfigError,
)
from ei_framework.api.coordination import Conflict
from ei_framework.api.learning import Learner
from ei_framework.sim.coordinator import Coordinator
from ei_framework.sim.greedy_state import GreedyState
from ei_framework.sim.motion import fleet_params
from ei_framework.sim.run_spec import PluginChoice, RunSpec
from ei_framework.sim.station_agenda import StationAgenda
from ei_framework.sim.task_executor import GreedyTaskExecutor, TaskExecutor
from ei_framework.sim.telemetry import TIMELINE_BIN_S, EpisodeListener, LearningTelemetry, letters_timeline
from ei_framework.sim.time_shares import TimeShares
from ei_framework.sim.warehouse_state import WarehouseState
from ei_framework.world.layout import initial_robot_positions
from ei_framework.world.stations import Station
from ei_framework.world.warehouse import build_greedy_warehouse, build_warehouse
from ei_framework.world.waypoint_graph import waypoint_graph

LOG_DRAIN_INTERVAL_S = 120.0
"""Simulated seconds between bulk reads of the kernel log: bounds its memory (about 10 MB at 1000 robots)
while keeping the fixed cost of a read (a few numpy calls) small beside a small fleet's run."""


def _params(cls: type[Any], choice: PluginChoice) -> Any:
    """A choice's parameters; None (a RunSpec built in code with a default) means the plugin's defaults."""
    return choice.params if choice.params is not None else cls.Params()


def _instance(registry: Any, choice: PluginChoice, *args: Any) -> Any:
    """The plugin a choice names, built with its parameters and ``args``."""
    cls = registry.get(choice.name)
    return cls(_params(cls, choice), *args)


class Simulation:
    """A warehouse, its fleet and its plugins, ready to run once."""

    def __init__(
        self, spec: RunSpec, learner_cls: type[Learner] | None = None, *, trace_decisions: bool = False
    ) -> None:
        """Build the world of ``spec``; ``learner_cls`` (default parameters) replaces ``spec.learner``.

        ``ei_framework.env`` passes a stand-in whose decisions come from outside: it draws the same learner
        stream as ``spec.learner`` would, so every other part of the run is seeded as in ``ei-run``.
        ``trace_decisions`` keeps every Python decision and cost of the run (tests compare them with the log).
        """
        self.spec = spec
        world = spec.world
        # The sixth stream (the greedy world's initial bucket spots) leaves the first five as they were.
        streams = np.random.SeedSequence(spec.seed).spawn(6)
        world_rng, place_rng, allocator_rng, method_rng, learner_rng, spot_rng = (
            np.random.default_rng(s) for s in streams
        )
        # The kernel's seed and the waypoint search's tie priority (greedy world): words of one state.
        kernel_seed, graph_seed = (
            int(v) for v in np.random.SeedSequence(spec.seed).generate_state(3, dtype=np.uint64)[1:]
        )
        greedy = world.layout == "waypoints"
        if greedy:
            self.warehouse = build_greedy_warehouse(world, world_rng, spot_rng)
        else:
            self.warehouse = build_warehouse(world, world_rng)
        # Section 2.8: the simple world's rule around the greedy world's stations and stored buckets.
        stations = np.array([s.xy for s in self._all_stations()]) if greedy else None
        buckets = self.warehouse.bucket_positions if greedy else None
        try:
            robots = initial_robot_positions(
                world, spec.robots, place_rng, stations=stations, buckets=buckets
            )
        except ValueError as error:
            raise ConfigError(f"robots={spec.robots}: the map has no room for them ({error})") from None
        params = fleet_params(
            world,
            spec.motion,
            dt=spec.dt_s,
            seed=kernel_seed,
        )
        self.fleet = _kernel.Fleet(
            params,
            _kernel.Discs(robots, np.full(spec.robots, world.robot_radius)),
            _kernel.Discs(
                np.ascontiguousarray(self.warehouse.bucket_positions, dtype=np.float64),
                np.full(world.n_buckets, world.bucket_radius),
            ),
        )
        self.graph: _kernel.WaypointGraph | None = None
        if greedy:
            layout = self.warehouse.waypoints
            assert layout is not None  # build_greedy_warehouse sets it
            self.graph = waypoint_graph(layout, world.robot_radius, graph_seed)
            self.fleet.set_waypoint_graph(self.graph, layout.positions)
            self.state: WarehouseState = GreedyState(self.warehouse, self.fleet, self.graph)
        else:
            self.state = WarehouseState(self.warehouse, self.fleet)
        view: AllocatorView = self.state  # all the allocator and the state features see of the run
        allocator_cls = ALLOCATORS.get(spec.allocator.name)
        self.allocator = allocator_cls(_params(allocator_cls, spec.allocator), view, allocator_rng)
        self.shares = TimeShares(spec.robots)
        # The active and passive intervals (paper section 3), booked by the kernel as it logs each event.
        self.intervals = self.fleet.interval_books
        self.intervals.keep_episodes = True
        self._agenda = StationAgenda(self._all_stations())
        if isinstance(self.state, GreedyState):
            self.executor: TaskExecutor = GreedyTaskExecutor(
                self.state, self.allocator, self._station_touched, self.shares
            )
        else:
            self.executor = TaskExecutor(
                self.state, self.allocator.next_task, self._station_touched, self.shares
            )
        choices = spec.actions or (spec.method,)
        methods = [_instance(METHODS, c, self.fleet, method_rng) for c in choices]
        features = [_instance(STATE_FEATURES, c, world) for c in spec.state]
        n_states = int(np.prod([f.size for f in features])) if features else 1
        actions = ActionSet.of((m.plugin_name, m.describe()) for m in methods)
        learner_args = (actions, spec.robots, n_states, learner_rng)
        if learner_cls is None:
            learner = _instance(LEARNERS, spec.learner, *learner_args)
        else:
            learner = learner_cls(learner_cls.Params(), *learner_args)
        reward = _instance(REWARDS, spec.reward)
        self.coordinator = Coordinator(
            methods,
            learner,
            reward,
            features,
            view,
            self.fleet,
            use_reflexes=spec.use_reflexes,
            use_kernel_learner=spec.use_kernel_learner,
            trace=trace_decisions,
        )
        self.learning = LearningTelemetry(self.coordinator, spec.end_s - spec.window_s)
        # Each drain hands the episodes completed since the last one to this listener, in one batch.
        self.on_episodes: EpisodeListener = self.learning.add
        # Each drained chunk of the kernel's event log, for a caller that tallies events (tests, benchmarks);
        # without one the log is emptied uncopied.
        self.log_listener: Callable[[npt.NDArray[np.void]], None] | None = None
        if self.coordinator.task_feature is not None:
            # The kernel learner reads the task feature from a value Python keeps current.
            self.executor.on_task_change = self.coordinator.task_changed
        self._station_wake = math.inf
        self._stations_dirty = True
        # The counters at the end of the warm-up (the origin of every whole-run statistic) and at the opening
        # of the measurement window; None until then.
        self._baseline: dict[str, Any] | None = None
        self._window_snapshot: dict[str, Any] | None = None
        self._wall_seconds: float | None = None

    # ---- the loop
    def run(self, observer: Callable[[Simulation], None] | None = None) -> dict[str, Any]:
        """Simulate ``duration_s`` seconds and return the run's summary (one results.jsonl record).

        ``observer``, if given, is called after every event Python handles and every station or window
        wake-up; tests use it to check invariants at every event. It costs nothing when absent.
        """
        on_conflict = self.coordinator.on_conflict
        for conflict in self.decisions(observer):
            on_conflict(conflict)
        return self.summary()

    def decisions(self, observer: Callable[[Simulation], None] | None = None) -> Iterator[Conflict]:
        """Run to the end, yielding each conflict the kernel stops for; the caller answers it before resuming.

        :meth:`run` answers with the coordinator's learner; ``ei_framework.env`` hands each conflict to an
        outside learner instead (``Coordinator.previous_cost`` and ``Coordinator.answer``). ``observer``
        runs after each answer, as in :meth:`run`. Once exhausted, :meth:`summary` gives the record.
        """
        spec = self.spec
        fleet = self.fleet
        warmup_end = spec.warmup_s
        end = spec.end_s
        window_start = end - spec.window_s
        next_drain = LOG_DRAIN_INTERVAL_S
        step_finished = self.executor.step_finished
        ends_step = (_kernel.ARRIVED, _kernel.COMMAND_DONE)
        started = time.perf_counter()
        # The reference's first step runs the robots before the word and letter managers, so every robot
        # asks for its first task while no station has a word or a bundle, and roams.
        self.executor.start(0.0)
        self.warehouse.settle()
        if warmup_end <= 0.0:
            self._baseline = self._counters(0.0)
        if window_start <= 0.0:
            self._open_window(0.0)
        # The hard stops (end, warm-up end, window opening) cut a step, as the reference's separate update
        # calls do; a station's next event ends one as a robot event does; log drains only take control back.
        # They move only when reached, so they are recomputed there.
        next_stop = self._next_stop(warmup_end, window_start, end)
        while True:
            if self._stations_dirty:
                self._station_wake = self._agenda.next_time()
                self._stations_dirty = False
            event = fleet.advance(next_stop, self._station_wake, next_drain)
            if event is not None:
                t, robot, kind, other_kind, other = event
                if kind in ends_step:
                    step_finished(robot, t)
                else:
                    yield Conflict(t, robot, kind, other_kind, other)
                if observer is not None:
                    observer(self)
                continue
            now = fleet.time
            # The kernel may stop up to TIME_SLACK before the time asked for; that moment counts as reached.
            reached = now + _kernel.TIME_SLACK
            if reached >= self._station_wake:
                self._serve_stations(now, reached)
            if reached >= next_drain:
                self._drain_log()
                next_drain += LOG_DRAIN_INTERVAL_S
            if self._baseline is None and reached >= warmup_end:
                self._end_warmup(now)
            if self._window_snapshot is None and reached >= window_start:
                self._open_window(now)
            if observer is not None:
                observer(self)
            if reached >= end:
                break
            next_stop = self._next_stop(warmup_end, window_start, end)
        self._wall_seconds = time.perf_counter() - started
        self._drain_log()
        self.shares.close(fleet.time)

    def summary(self) -> dict[str, Any]:
        """The finished run's record (RuntimeError before :meth:`decisions` has run to the end)."""
        if self._wall_seconds is None:
            raise RuntimeError("the run has not finished: summary() needs decisions() run to its end")
        return self._summary(self._wall_seconds)

    def _all_stations(self) -> list[Station]:
        return [*self.warehouse.word_stations, *self.warehouse.letter_stations]

    def _station_touched(self, station: Station) -> None:
        self._agenda.touched(station)
        self._stations_dirty = True

    def _serve_stations(self, now: float, reached: float) -> None:
        """Advance the due stations in station order and release the robots whose transfers ended.

        A released robot leaves by a move step and files no request, so serving one station never makes
        another one due: the due set is fixed when the wake-up starts, as a scan of every station found it.
        """
        for station in self._agenda.due(reached):
            for transfer in station.advance(reached):
                self.executor.transfer_finished(transfer.robot, now)
            self._agenda.touched(station)
        self.warehouse.settle()
        self._stations_dirty = True

    def _next_stop(self, warmup_end: float, window_start: float, end: float) -> float:
        stop = end
        if self._baseline is None:
            stop = min(stop, warmup_end)
        if self._window_snapshot is None:
            stop = min(stop, window_start)
        return stop

    def _counters(self, now: float) -> dict[str, Any]:
        """Every counter the summary reports as a difference: at the warm-up's end and the window opening."""
        return {
            "time": now,
            "letters_placed": self.warehouse.letters_placed,
            "words_completed": self.warehouse.words_completed,
            "letters_in_completed_words": self.warehouse.letters_in_completed_words,
            "collisions": np.asarray(self.fleet.collisions).sum(axis=0).copy(),
            "distance": float(np.sum(self.fleet.distance_travelled)),
            "conflicts": self.intervals.total_decisions,
            "python_decisions": self.coordinator.decisions,
            "kernel_steps": int(self.fleet.steps_taken),
            "dropped_requests": self._dropped_requests(),
        }

    def _dropped_requests(self) -> int:
        return int(sum(s.dropped_requests for s in self._all_stations()))

    def _drain_log(self) -> None:
        """Empty the kernel's log (the memory it holds stays bounded) and pass on the completed episodes."""
        fleet = self.fleet
        if self.log_listener is not None:
            self.log_listener(fleet.drain_log())
        else:
            fleet.clear_log()
        self.on_episodes(*self.intervals.drain_episodes(fleet.time))

    def _restart_counts(self, now: float) -> dict[str, Any]:
        """Restart the interval books and time shares at ``now``; the counters there, to subtract later."""
        self._drain_log()
        self.intervals.restart(now)
        self.shares.restart(now)
        return self._counters(now)

    def _end_warmup(self, now: float) -> None:
        """The reference's statistics reset: what follows is measured; robots, stock and learners carry on."""
        self._baseline = self._restart_counts(now)
        self.learning.start_at(now)  # after the drain: the warm-up's last episodes are forgotten too

    def _open_window(self, now: float) -> None:
        self._window_snapshot = self._restart_counts(now)

    # ---- results
    def _label(self) -> str:
        """``original`` for a fixed single method; ``stateless_q(paper_base)`` when learning."""
        coordinator = self.coordinator
        if coordinator.learner.constant_action is not None:
            return coordinator.actions[coordinator.learner.constant_action].describe()
        label = f"{coordinator.learner.plugin_name}({self.spec.actions_name})"
        if self.spec.state:
            label += "[" + ",".join(c.name for c in self.spec.state) + "]"
        return label

    def _summary(self, wall_seconds: float) -> dict[str, Any]:
        """The record: whole-run values count from the end of the warm-up, window values from its opening."""
        spec = self.spec
        fleet = self.fleet
        now = fleet.time
        current = self._counters(now)
        base = self._baseline if self._baseline is not None else current
        snap = self._window_snapshot if self._window_snapshot is not None else current
        collisions = current["collisions"] - base["collisions"]
        window_collisions = current["collisions"] - snap["collisions"]
        active = self.intervals.active_seconds(now)
        passive = self.intervals.passive_seconds(now)
        by_kind = self.intervals.conflicts_by_kind
        origin = base["time"]
        # A letter placed at the warm-up's last moment was counted before the reset, as the counters have it.
        placed = [
            t - origin
            for station in self.warehouse.word_stations
            for t in station.placement_times
            if t > origin
        ]
        return {
            "seed": spec.seed,
            "robots": spec.robots,
            "method": self._label(),
            "allocator": spec.allocator.name,
            "letters_placed": current["letters_placed"] - base["letters_placed"],
            "letters_placed_window": current["letters_placed"] - snap["letters_placed"],
            "letters_timeline_bin_s": TIMELINE_BIN_S,
            "letters_timeline": letters_timeline(placed, now - origin),
            "words_completed": current["words_completed"] - base["words_completed"],
            "words_completed_window": current["words_completed"] - snap["words_completed"],
            "letters_in_completed_words": current["letters_in_completed_words"]
            - base["letters_in_completed_words"],
            "collisions": {k: int(v) for k, v in zip(("robot", "bucket", "wall"), collisions, strict=True)},
            "collisions_window": {
                k: int(v) for k, v in zip(("robot", "bucket", "wall"), window_collisions, strict=True)
            },
            "conflicts": current["conflicts"] - base["conflicts"],
            "conflicts_window": {
                "robot": int(by_kind[_kernel.ROBOT]),
                "bucket": int(by_kind[_kernel.BUCKET]),
                "wall": int(by_kind[_kernel.WALL]),
                "blocked": int(self.intervals.blocked.sum()),
            },
            "active_share_window": float(active.sum() / max(active.sum() + passive.sum(), 1e-12)),
            "distance": current["distance"] - base["distance"],
            "distance_window": current["distance"] - snap["distance"],
            "time_shares_window": self.shares.shares(),
            "dropped_requests": current["dropped_requests"] - base["dropped_requests"],
            "python_decisions": current["python_decisions"] - base["python_decisions"],
            "learning": self.learning.record(now),
            "sim_seconds": now - origin,
            "warmup_seconds": origin,
            "window_seconds": now - snap["time"],
            "wall_seconds": wall_seconds,
            "kernel_steps": current["kernel_steps"] - base["kernel_steps"],
            "config": spec.record,
        }
