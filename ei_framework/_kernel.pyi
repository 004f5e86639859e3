"""The compiled collision kernel (C++17, Eigen) of ei_framework.

The kernel advances the whole fleet -- kinematics, collisions, conflict detection and the per-step
controllers of the reference simulator -- and hands Python *events*. Python reacts per event (arrived,
conflict, blocked, manoeuvre done, ...), never per robot per step.

Arrays cross the boundary without per-element copies: inputs must be float64 arrays of the documented
shape (anything else raises ``ValueError`` naming the argument; a non-contiguous or misaligned array is
copied once), and the state properties of :class:`Fleet` are read-only numpy views into the kernel's own
memory, valid while the fleet lives.
"""

from typing import Final

import numpy as np
import numpy.typing as npt

# Event kinds (``Event.kind`` / ``EVENT_DTYPE['kind']``).
ARRIVED: Final[int]  # a move_to reached its goal at rest; the task command is now idle
COMMAND_DONE: Final[int]  # a drive or hold task command ran its duration out
CONFLICT: Final[int]  # the forward-cone test of a move_to found an obstacle closer than the look-ahead
BLOCKED: Final[int]  # a move_to stood still longer than the stuck time
MANOEUVRE_DONE: Final[int]  # a manoeuvre ended and the task command resumed
COLLIDED: Final[int]  # a move was rejected; other_kind tells by what

# Object kinds (``other_kind`` of events, ``kind`` of obstacles).
NONE: Final[int]
ROBOT: Final[int]
BUCKET: Final[int]
WALL: Final[int]

# Wall indices (``other`` when other_kind == WALL).
WEST: Final[int]
EAST: Final[int]
SOUTH: Final[int]
NORTH: Final[int]

# Task command kinds (``Fleet.task_kinds``) and manoeuvre kinds (``Fleet.manoeuvre_kinds``).
TASK_IDLE: Final[int]
TASK_MOVE_TO: Final[int]
TASK_DRIVE: Final[int]
TASK_HOLD: Final[int]
TASK_ROUTE_TO: Final[int]
MANOEUVRE_NONE: Final[int]
MANOEUVRE_EVADE: Final[int]
MANOEUVRE_DRIVE: Final[int]
MANOEUVRE_HOLD: Final[int]
MANOEUVRE_PROCEED: Final[int]

# Reflex kinds (``Reflex.kind``): manoeuvres the kernel installs on a conflict/blocked event by itself.
REFLEX_ASK: Final[int]  # no reflex: the event stops advance() and Python decides
REFLEX_EVADE: Final[int]  # reference evade; duration = commitment (s)
REFLEX_DRIVE_RELATIVE: Final[int]  # heading + angle (+ uniform noise within +-spread), speed, duration
REFLEX_DRIVE_ABSOLUTE: Final[int]  # absolute heading angle, speed, duration
REFLEX_DRIVE_BEST_EVADE: Final[int]  # best-evade heading, speed, duration
REFLEX_HOLD: Final[int]  # stand still for duration
REFLEX_PROCEED: Final[int]  # keep doing the task with the conflict test off (stuck rule kept) for duration
REFLEX_AGGRESSION: Final[int]  # random aggression vs a robot: proceed if more aggressive, else back away

TIME_SLACK: Final[float]  # seconds; advance(until) may stop this much before until
EVENT_DTYPE: np.dtype  # fields: time f8, robot i4, kind i1, other_kind i1, other i4, action i2
"""``action``: for a conflict or blocked event the kernel learner decided, the index it chose; else -1."""

# State feature kinds of a kernel learner (``StateFeature.kind``).
FEATURE_POSITION: Final[int]
FEATURE_HEADING: Final[int]
FEATURE_TASK: Final[int]

NO_WAYPOINT: Final[int]  # -1: what WaypointGraph.next_waypoint returns when it finds no step

Event = tuple[float, int, int, int, int]
"""(time_s, robot, kind, other_kind, other) as returned by :meth:`Fleet.advance`."""

class Random:
    """The kernel's seeded generator (xoshiro256**), with the kernel learner's draw semantics.

    A Python learner given one as its ``random`` draws exactly what the kernel learner with the same seed
    draws, which is how the two are tested to decide identically.
    """

    def __init__(self, seed: int) -> None: ...
    def random(self) -> float:
        """Uniform in [0, 1), 53 random bits."""
    def randrange(self, n: int) -> int:
        """Uniform integer in [0, n), unbiased; ValueError if n <= 0."""

class MersenneRandom:
    """CPython's ``random.Random(seed)`` stream (MT19937): the kernel learner's draws with ``mersenne``."""

    def __init__(self, seed: int) -> None: ...
    def random(self) -> float:
        """``random.Random.random()``."""
    def randrange(self, n: int) -> int:
        """``random.Random.randrange(n)``; ValueError unless 0 < n < 2**32."""

class StateFeature:
    """One discrete feature of a kernel learner's state, the same formula as the Python feature."""

    @staticmethod
    def position(x_cells: int, y_cells: int, width: float, height: float) -> StateFeature:
        """Cell row * x_cells + column of a grid over a width x height map (map units), clamped."""
    @staticmethod
    def heading(bins: int) -> StateFeature:
        """Heading bin, bin 0 starting at -pi, bins of 2 pi / bins."""
    @staticmethod
    def task(values: int) -> StateFeature:
        """The task state set with ``Fleet.set_task_state`` (0 .. values-1)."""
    @property
    def kind(self) -> int: ...  # FEATURE_*
    @property
    def size(self) -> int: ...
    def value(self, x: float, y: float, heading: float, task: int) -> int:
        """The feature's value for a robot at (x, y) with this heading (rad) and task state.

        As the Python features: a finite position off the map is clamped into the nearest cell and any
        finite heading wrapped; a non-finite position or heading, or a task state outside [0, size), raises
        ``ValueError``.
        """

class Reflex:
    """A manoeuvre the kernel applies by itself (``set_reflex``) or now (``apply_reflex``).

    The one reflex type of the project; ``ei_framework.api.Reflex`` is this class. Immutable; compared,
    hashed and pickled by its fields. Made with a kind that is not a ``REFLEX_*``
    constant, a negative or non-finite duration, speed or spread, or a non-finite angle, it raises
    ``ValueError`` naming the field (for the kind: every allowed name).
    """

    def __init__(
        self,
        kind: int,
        duration_s: float = 0.0,
        speed: float = 0.0,
        angle_rad: float = 0.0,
        spread_rad: float = 0.0,
    ) -> None: ...
    @property
    def kind(self) -> int: ...  # REFLEX_*
    @property
    def duration_s(self) -> float: ...  # seconds (REFLEX_EVADE: the commitment)
    @property
    def speed(self) -> float: ...  # map units / s
    @property
    def angle_rad(self) -> float: ...  # relative turn (DRIVE_RELATIVE) or bearing (DRIVE_ABSOLUTE)
    @property
    def spread_rad(self) -> float: ...  # DRIVE_RELATIVE: uniform noise within +-spread, drawn by the kernel

class LearnerParams:
    """The rules of a kernel Q learner (``Fleet.install_learner``); rates in [0, 1], checked at install."""

    rho: float  # learning rate
    epsilon: float  # exploration probability
    gamma: float  # discount; multistate only
    multistate: bool  # False: one row per robot (stateless); True: a row per state, bootstrapped
    # Per action its class (hierarchical: class first, then member; stateless only); empty: flat.
    classes: list[int]
    mersenne: bool  # draw from random.Random's stream (MersenneRandom) instead of Random
    def __init__(
        self,
        rho: float = 0.5,
        epsilon: float = 0.1,
        gamma: float = 0.0,
        multistate: bool = False,
        classes: list[int] = ...,
        mersenne: bool = False,
    ) -> None: ...

class FleetParams:
    """Every constant of the stepper; defaults are the reference simulator's (alphabet-soup reference)."""

    width: float  # map units
    height: float  # map units
    dt: float  # seconds per step, when reference_steps is False
    reference_steps: bool  # the reference's time advance: to the earliest event, in [min_step, max_step]
    min_step: float  # seconds (reference: tolerance / 3 / max speed)
    max_step: float  # seconds (reference: 1.8 robot radii / max speed)
    max_speed: float  # map units / s
    max_accel: float  # map units / s^2
    collision_penalty: float  # seconds frozen after a rejected move
    arrival_tolerance: float  # map units
    cone_half_angle: float  # radians
    cone_lookahead: float  # map units (centre distance)
    cone_walls: bool  # walls count in the conflict test (off in the reference)
    evade_radius: float  # map units, gap-seeking neighbourhood
    south_wall_quirk: bool  # reference bug: y = 0 wall at bearing 3*pi/2
    evade_wait_probability: float  # per evade evaluation (a fixed dt rescales it from reference_dt)
    evade_exit_probability: float  # per evade evaluation (a fixed dt rescales it from reference_dt)
    reference_dt: float  # seconds; the fixed step the probabilities are defined at
    conflict_commit: float  # s, the world's commitment after a conflict (read by original, not the stepper)
    stuck_evaluations: int  # move evaluations in a row at speed 0 before BLOCKED
    cruise_estimate_quirk: bool  # reference bug in the cruise commitment estimate
    float_velocity_quirk: bool  # reference steps: the reference's single-precision motion arithmetic
    quadtree_wait_quirk: bool  # evade wait test sees only discs in quadtree leaves near the robot (reference)
    robot_interaction: bool  # False = GoThru (robots, and the buckets they carry, pass through each other)
    bucket_interaction: bool  # False with robot_interaction False = nothing interacts but walls
    seed: int
    stop_mask: int  # bit k set = event kind k stops advance(); others are only logged
    # The move rules (cpp/kernel/move_rules.hpp): defaults are the simple world's, use_driver_rules() sets the
    # greedy world's driver (docs/greedy-world.md sections 5-6).
    walls_alone_make_gap: bool  # best evade: walls alone give a gap direction (driver)
    arrival_first: bool  # arrival tested before the conflict test and the stuck rule
    commitment_evade_test_only: bool  # during a commitment, moving or not, only the evade test runs
    evade_test_needs_sight: bool  # conflict test and stuck rule only with something within the look-ahead
    lookahead_floor_radii: float  # look-ahead radius at least this many robot radii (simple 3, driver 2.3)
    horizon_floor: float  # s, look-ahead horizon at least this (simple 0.001, driver 0.05)
    stale_horizon_quirk: bool  # with nothing pending the horizon is the last one computed (NaN path)
    scaled_cruise_estimate: bool  # cruise estimate with frustrated acceleration, goal shortened by tolerance
    evade_renews_commitment: bool  # evade commits for (sqrt(2ar + v^2) - v) / 2a at each proceed
    evade_exit_resnaps: bool  # leaving evade re-snaps the current waypoint to the nearest (with a graph)
    def __init__(self) -> None: ...
    def use_driver_rules(self) -> None:
        """Set the greedy world's driver: every move rule above and walls_alone_make_gap."""

class IntervalBooks:
    """Active and passive intervals per robot (paper section 3), booked event by event.

    A decision (CONFLICT or BLOCKED) opens an active interval, its MANOEUVRE_DONE closes it and opens a
    passive one, which the robot's next decision closes; the time before a robot's first decision is
    passive. An episode is a decision, its manoeuvre's end and the robot's next decision; the last
    decision of each robot stays open. A fleet's books see every event it logs; standalone books (tests)
    see what ``record`` gives them.
    """

    def __init__(self, robots: int) -> None: ...
    def record(self, time: float, robot: int, kind: int, other_kind: int = 0, action: int = -1) -> None:
        """Book one event (kinds other than CONFLICT, BLOCKED and MANOEUVRE_DONE are ignored)."""
    def restart(self, now: float) -> None:
        """Forget sums and counts before ``now``; open intervals go on from it (total_decisions stays)."""
    def active_seconds(self, now: float) -> npt.NDArray[np.float64]:
        """(N,) active seconds since the last restart, an open interval counted up to ``now``."""
    def passive_seconds(self, now: float) -> npt.NDArray[np.float64]:
        """(N,) passive seconds since the last restart, an open interval counted up to ``now``."""
    def drain_episodes(
        self, now: float
    ) -> tuple[
        npt.NDArray[np.int64],
        npt.NDArray[np.float64],
        npt.NDArray[np.float64],
        npt.NDArray[np.float64],
        npt.NDArray[np.int16],
        float,
    ]:
        """Hand over and forget the episodes completed since the last drain (kept only with keep_episodes).

        (robot, conflict time, active s, passive s, kernel action) ordered by robot, each robot's in time
        order, and the time before which no further episode can start (no event is booked before ``now``
        from here on).

        Raises RuntimeError if decisions and manoeuvre ends ever failed to alternate for a robot (a
        conflict went unanswered, or a manoeuvre no decision started ended).
        """
    keep_episodes: bool
    @property
    def conflicts(self) -> npt.NDArray[np.int64]: ...  # (N,) CONFLICT decisions since the last restart
    @property
    def blocked(self) -> npt.NDArray[np.int64]: ...  # (N,) BLOCKED decisions since the last restart
    @property
    def conflicts_by_kind(self) -> npt.NDArray[np.int64]: ...  # (4,) decisions by what was met, NONE..WALL
    @property
    def total_decisions(self) -> int: ...  # over the whole run, never restarted
    @property
    def fault(self) -> str: ...  # empty while decisions and manoeuvre ends alternated
    @property
    def robot_count(self) -> int: ...

class Fleet:
    """All robots and buckets of one world, stepped together.

    Robots (N) and buckets (M) start where their ``Discs`` are, each inside the map with a radius > 0
    (ValueError naming ``robot_centres``, ``robot_radii``, ``bucket_centres`` or ``bucket_radii`` otherwise).
    """

    def __init__(self, params: FleetParams, robots: Discs, buckets: Discs) -> None: ...

    # Task commands: what the robot does for the warehouse. Each replaces the previous task command.
    def move_to(self, robot: int, x: float, y: float, detect_conflicts: bool = True) -> None:
        """Reference move behaviour towards (x, y); ARRIVED when within tolerance at rest."""
    def drive(self, robot: int, heading: float, speed: float, duration: float) -> None:
        """Drive along a heading (rad) at a speed for a duration (s); COMMAND_DONE at the end."""
    def hold(self, robot: int, duration: float) -> None:
        """Stand still for a duration (s, may be inf); COMMAND_DONE at the end."""
    def idle(self, robot: int) -> None:
        """Clear the task command; the robot brakes and stands, raising nothing."""
    def route_to(self, robot: int, destination: int, detect_conflicts: bool = True) -> None:
        """Drive along the waypoint graph to waypoint ``destination``; ARRIVED only there.

        The robot's current waypoint (snapped to the nearest when it has none) is its target; at each
        arrival there, within tolerance and at rest, the graph's next_waypoint gives the next one.
        ValueError without a graph or for a destination out of range.
        """
    def set_waypoint_graph(
        self, graph: WaypointGraph | None, positions: npt.NDArray[np.float64] | None = None
    ) -> None:
        """Attach ``graph`` (None detaches), with its waypoint positions (W, 2) as it was built with.

        Clears every robot's current waypoint; from then on the fleet keeps ``graph.robot_counts`` for its
        robots, and a move_to leaves the robot's waypoint. ValueError while a robot has a route_to command.
        """

    # Manoeuvres: coordination overrides; when one ends MANOEUVRE_DONE is logged and the task resumes.
    def begin_evade(self, robot: int, commit: float) -> None: ...
    def begin_drive(self, robot: int, heading: float, speed: float, duration: float) -> None: ...
    def begin_hold(self, robot: int, duration: float) -> None: ...
    def begin_proceed(self, robot: int, duration: float) -> None:
        """Task continues, conflict test off; a BLOCKED meanwhile ends the proceed (MANOEUVRE_DONE) first."""
    def end_manoeuvre(self, robot: int) -> None: ...
    def set_reflex(self, robot: int, trigger: int, reflex: Reflex) -> None:
        """The manoeuvre to apply by itself on trigger (CONFLICT or BLOCKED); robot -1 = all robots.

        ``Reflex(REFLEX_ASK)`` makes the trigger stop advance() and leaves the decision to Python.
        """
    def apply_reflex(self, robot: int, reflex: Reflex, other_kind: int = ..., other: int = -1) -> None:
        """Install a reflex's manoeuvre now, exactly as the kernel would on a conflict.

        Same heading arithmetic, same random draws: ``CoordinationMethod.respond``'s default.
        ``other_kind``/``other`` name what the robot met (REFLEX_AGGRESSION compares with a ROBOT).
        """
    def install_learner(
        self,
        params: LearnerParams,
        features: list[StateFeature],
        action_reflexes: list[tuple[Reflex, Reflex]],
        seed: int,
    ) -> None:
        """From now on a kernel Q learner decides every CONFLICT and BLOCKED without stopping advance().

        Per decision, exactly the Coordinator's Python order: the EI of the robot's previous choice (from
        its previous conflict to its latest resume, and from then to now; none at its first conflict), the
        update (stateless: Q(a) += rho (R - Q(a)); multistate: Q(s,a) += rho (R + gamma min Q(s') - Q(s,a))),
        epsilon-greedy on the smallest Q with this seed's own stream (with ``params.classes``: over the
        classes' Q, then over the chosen class's members; one cost updates both), then action a's reflex for
        the trigger (``action_reflexes[a]`` = (on CONFLICT, on BLOCKED), none REFLEX_ASK). The state is the
        features' mixed-radix combination in list order. Reflexes from set_reflex are then unused.
        """
    def set_task_state(self, robot: int, value: int) -> None:
        """The value a FEATURE_TASK feature reads for this robot; set it whenever the robot's task changes."""
    @property
    def has_learner(self) -> bool: ...
    def learner_q(self, robot: int, state: int) -> npt.NDArray[np.float64]:
        """A copy of the robot's Q row for ``state`` (zeros if never visited), one value per action."""
    def learner_states(self, robot: int) -> list[int]:
        """The states whose rows exist (visited by a choice or an update), ascending."""
    def learner_greedy(self, robot: int, state: int) -> int:
        """The smallest Q of the state, first on ties, without drawing (classes: best class, best member)."""
    def learner_greedy_member(self, robot: int, cls: int) -> int:
        """With classes: the action of class ``cls`` with the smallest Q, first on ties, without drawing."""
    def learner_class_q(self, robot: int) -> list[float]:
        """With classes: a copy of the robot's class Q values, one per class."""
    def set_aggression(self, robot: int, value: float) -> None:
        """Stage a robot's latest aggression draw, in [0, 1] or NaN for none."""
    def set_heading(self, robot: int, heading: float) -> None: ...
    def pickup(self, robot: int, bucket: int, reach: float) -> bool:
        """Reference pickup rule; True if the robot now carries the bucket."""
    def setdown(self, robot: int) -> bool:
        """Reference setdown rule; True if the bucket was set down."""
    def place_bucket(self, bucket: int, x: float, y: float) -> None: ...
    def advance(self, until: float, wake: float = ..., checkpoint: float = ...) -> Event | None:
        """Step until a stopping event (returned) or until time >= min(until, wake, checkpoint) (None).

        ``until`` cuts the last step; ``wake`` (a station's next event) ends a reference step as a robot
        event does; ``checkpoint`` returns control at the first step end after it without shaping steps.
        """
    def drain_log(self) -> npt.NDArray[np.void]:
        """Every event since the last drain, as an EVENT_DTYPE array; empties the log."""

    def clear_log(self) -> None:
        """Empty the log without copying it (the interval books have already booked every event)."""
    @property
    def interval_books(self) -> IntervalBooks:
        """The fleet's interval books (valid while the fleet lives), booked as each event is logged."""

    def is_position_free(self, robot: int, x: float, y: float) -> bool: ...
    def best_evade_heading(self, robot: int) -> float: ...
    def cone_obstacle(self, robot: int) -> tuple[int, int, float]:
        """(kind, index, centre distance) of the forward-cone conflict, kind NONE if none."""

    @property
    def time(self) -> float: ...
    @property
    def steps_taken(self) -> int: ...  # completed steps
    @property
    def robot_count(self) -> int: ...
    @property
    def bucket_count(self) -> int: ...
    @property
    def params(self) -> FleetParams: ...
    @property
    def positions(self) -> npt.NDArray[np.float64]: ...  # (N, 2)
    @property
    def velocities(self) -> npt.NDArray[np.float64]: ...  # (N, 2)
    @property
    def headings(self) -> npt.NDArray[np.float64]: ...  # (N,)
    @property
    def target_speeds(self) -> npt.NDArray[np.float64]: ...  # (N,), the speed the last act set, map units / s
    @property
    def goals(self) -> npt.NDArray[np.float64]: ...  # (N, 2), last move_to goal
    @property
    def frozen_until(self) -> npt.NDArray[np.float64]: ...  # (N,)
    @property
    def distance_travelled(self) -> npt.NDArray[np.float64]: ...  # (N,)
    @property
    def last_conflict_time(self) -> npt.NDArray[np.float64]: ...  # (N,), -inf before the first
    @property
    def last_resume_time(self) -> npt.NDArray[np.float64]: ...  # (N,), -inf before the first
    @property
    def collisions(self) -> npt.NDArray[np.int64]: ...  # (N, 3): by robot, bucket, wall
    @property
    def carrying(self) -> npt.NDArray[np.int32]: ...  # (N,), bucket index or -1
    @property
    def task_kinds(self) -> npt.NDArray[np.int8]: ...  # (N,)
    @property
    def manoeuvre_kinds(self) -> npt.NDArray[np.int8]: ...  # (N,)
    @property
    def bucket_positions(self) -> npt.NDArray[np.float64]: ...  # (M, 2)
    @property
    def aggression(self) -> npt.NDArray[np.float64]: ...  # (N,), latest draws, NaN before the first
    @property
    def bucket_carriers(self) -> npt.NDArray[np.int32]: ...  # (M,), robot index or -1
    @property
    def robot_radii(self) -> npt.NDArray[np.float64]: ...  # (N,), map units
    @property
    def bucket_radii(self) -> npt.NDArray[np.float64]: ...  # (M,), map units
    @property
    def current_waypoints(self) -> npt.NDArray[np.int32]: ...  # (N,), waypoint driven to or stood at, or -1
    @property
    def route_destinations(self) -> npt.NDArray[np.int32]: ...  # (N,), route_to destination, or -1

class MapRect:
    """The map: [0, width] x [0, height], map units; both finite and > 0 (ValueError otherwise)."""

    def __init__(self, width: float, height: float) -> None: ...
    @property
    def width(self) -> float: ...
    @property
    def height(self) -> float: ...

class Discs:
    """Discs for the geometry queries, checked and copied when made (later edits do not reach it).

    ``centres`` must be a float64 array of shape (N, 2) and ``radii`` one of shape (N,), finite, radii >= 0;
    otherwise ``ValueError`` names the argument.
    """

    def __init__(
        self,
        centres: npt.NDArray[np.float64],  # (N, 2), map units
        radii: npt.NDArray[np.float64],  # (N,), map units
    ) -> None: ...
    def __len__(self) -> int: ...

class MovingDisc:
    """A disc at constant velocity (``time_to_collision``); finite, radius >= 0, else ValueError naming it."""

    def __init__(
        self, position: tuple[float, float], velocity: tuple[float, float], radius: float
    ) -> None: ...
    @property
    def position(self) -> tuple[float, float]: ...
    @property
    def velocity(self) -> tuple[float, float]: ...  # map units / s
    @property
    def radius(self) -> float: ...  # map units

class NeighbourQuery:
    """The query disc of ``neighbours_of``: discs whose surfaces are at most ``gap`` from it, but ``exclude``.

    ``centre`` finite, ``radius`` and ``gap`` finite and >= 0 (map units), else ValueError naming the field;
    ``exclude`` is an index of the queried discs, or -1 for none.
    """

    def __init__(self, centre: tuple[float, float], radius: float, gap: float, exclude: int = -1) -> None: ...
    @property
    def centre(self) -> tuple[float, float]: ...
    @property
    def radius(self) -> float: ...
    @property
    def gap(self) -> float: ...
    @property
    def exclude(self) -> int: ...

class ConeQuery:
    """Robot ``robot``, heading ``heading`` (radians), asks ``nearest_in_cone``, by the reference's rule.

    ``carried_bucket`` is the robot's own bucket or -1 (then buckets are ignored). ``half_angle`` (radians)
    and ``lookahead`` (map units) must be finite and >= 0; ``walls`` counts walls as obstacles;
    ``robot_interaction`` / ``bucket_interaction`` say which kinds count (as in ``FleetParams``). Bad values
    raise ValueError naming the field; ``nearest_in_cone`` checks that ``robot`` and ``carried_bucket``
    index its discs.
    """

    def __init__(
        self,
        robot: int,
        heading: float,
        carried_bucket: int = -1,
        *,
        half_angle: float = ...,  # pi / 4 + 0.5
        lookahead: float = 12.0,
        walls: bool = False,
        robot_interaction: bool = True,
        bucket_interaction: bool = True,
    ) -> None: ...
    @property
    def robot(self) -> int: ...
    @property
    def heading(self) -> float: ...
    @property
    def carried_bucket(self) -> int: ...
    @property
    def half_angle(self) -> float: ...
    @property
    def lookahead(self) -> float: ...
    @property
    def walls(self) -> bool: ...
    @property
    def robot_interaction(self) -> bool: ...
    @property
    def bucket_interaction(self) -> bool: ...

class BestEvadeQuery:
    """Where ``best_evade_heading`` seeks a gap from: a robot at ``position`` heading ``heading`` (radians).

    Neighbours whose discs meet the circle of ``radius`` (finite, > 0, map units) count; ``south_wall_quirk``
    reproduces the reference's bearing of the y = 0 wall (see ``FleetParams``). Bad values raise ValueError
    naming the field.
    """

    def __init__(
        self,
        position: tuple[float, float],
        heading: float,
        *,
        radius: float = 12.0,
        south_wall_quirk: bool = True,
    ) -> None: ...
    @property
    def position(self) -> tuple[float, float]: ...
    @property
    def heading(self) -> float: ...
    @property
    def radius(self) -> float: ...
    @property
    def south_wall_quirk(self) -> bool: ...

def pairs_within(discs: Discs, map: MapRect, gap: float) -> npt.NDArray[np.int32]:
    """All pairs i < j whose surfaces are at most gap (>= 0) apart, (K, 2), sorted lexicographically."""

def neighbours_of(discs: Discs, map: MapRect, query: NeighbourQuery) -> npt.NDArray[np.int32]:
    """Indices of the discs whose surfaces are at most query.gap from the query disc, ascending."""

def nearest_in_cone(robots: Discs, buckets: Discs, map: MapRect, query: ConeQuery) -> tuple[int, int, float]:
    """(kind, index, centre distance) of the reference's forward-cone conflict, kind NONE if none."""

def time_to_collision(a: MovingDisc, b: MovingDisc, horizon: float) -> float:
    """Earliest touching time in [0, horizon] (horizon >= 0, seconds) of two discs; inf if none."""

def best_evade_heading(neighbours: Discs, map: MapRect, query: BestEvadeQuery) -> float:
    """The reference's gap-seeking direction (radians) among ``neighbours`` (those the caller selected)."""

def wrap_angle(angle: float) -> float:
    """``angle`` wrapped to (-pi, pi], radians, as the kernel wraps the headings it forms."""

DYNAMIC_WINDOW_MAX_CANDIDATES: Final[int]  # the most headings x speeds one evaluation may have (2**20)

class DynamicWindowRobot:
    """The robot a dynamic window is evaluated for: its centre, velocity, footprint radius and goal."""

    def __init__(
        self,
        position: tuple[float, float],
        velocity: tuple[float, float],
        radius: float,
        goal: tuple[float, float],
    ) -> None: ...
    @property
    def position(self) -> tuple[float, float]: ...
    @property
    def velocity(self) -> tuple[float, float]: ...  # map units / s
    @property
    def radius(self) -> float: ...  # map units
    @property
    def goal(self) -> tuple[float, float]: ...

class MovingDiscs:
    """Obstacle discs with constant velocities, checked and copied when made (later edits do not reach it)."""

    def __init__(
        self,
        centres: npt.NDArray[np.float64],  # (K, 2)
        velocities: npt.NDArray[np.float64],  # (K, 2), map units / s
        radii: npt.NDArray[np.float64],  # (K,)
    ) -> None: ...
    def __len__(self) -> int: ...

class DynamicWindowParams:
    """Options of the dynamic-window evaluation (keywords only); immutable, checked when made."""

    @property
    def max_speed(self) -> float: ...  # map units / s, > 0
    @property
    def max_accel(self) -> float: ...  # map units / s^2, >= 0; reachable: |v - v_now| <= max_accel * window
    @property
    def window(self) -> float: ...  # seconds, >= 0
    @property
    def horizon(self) -> float: ...  # seconds, > 0; a candidate touching anything in it is discarded
    @property
    def headings(self) -> int: ...  # candidate headings over the full circle, >= 1
    @property
    def speeds(self) -> int: ...  # speeds in (0, max_speed], >= 1; headings x speeds <= 2**20
    @property
    def weight_goal(self) -> float: ...  # weight of (1 + cos(angle to goal)) / 2
    @property
    def weight_clearance(self) -> float: ...  # weight of min(clearance, clearance_cap) / clearance_cap
    @property
    def weight_speed(self) -> float: ...  # weight of speed / max_speed
    @property
    def clearance_cap(self) -> float: ...  # map units, > 0
    def __init__(
        self,
        *,
        max_speed: float = 50.0,
        max_accel: float = 100.0,
        window: float = 0.25,
        horizon: float = 1.0,
        headings: int = 32,
        speeds: int = 5,
        weight_goal: float = 1.0,
        weight_clearance: float = 1.0,
        weight_speed: float = 0.5,
        clearance_cap: float = 24.0,
    ) -> None: ...

class DynamicWindowResult:
    """The best collision-free reachable candidate; ``found`` False when every candidate collides."""

    @property
    def found(self) -> bool: ...
    @property
    def heading(self) -> float: ...  # radians, in (-pi, pi]
    @property
    def speed(self) -> float: ...  # map units / s
    @property
    def score(self) -> float: ...
    @property
    def candidates_kept(self) -> int: ...

def evaluate_dynamic_window(
    robot: DynamicWindowRobot, obstacles: MovingDiscs, map: MapRect, params: DynamicWindowParams
) -> DynamicWindowResult:
    """The dynamic window (Fox, Burgard and Thrun) of a holonomic robot.

    Candidates: rest first, then each heading from 0 with its speeds ascending; the first best score wins.
    Walls always count. Checks for signals every 1024 candidates, so Ctrl-C interrupts a long evaluation.
    """

class WaypointGraph:
    """The greedy world's waypoint graph and route search (``docs/greedy-world.md`` sections 3 and 4).

    Built once from a layout's arrays (:func:`ei_framework.world.waypoint_graph.waypoint_graph` passes them
    from a ``WaypointLayout``); the arrays are checked and copied, and bad ones raise ``ValueError`` naming
    the argument. It keeps each waypoint's count of robots whose current waypoint it is, the crowding that
    the search penalises. The search runs in single precision, as the reference's, and breaks ties between
    open nodes of equal cost plus estimate by a random priority over waypoints drawn from ``seed`` (the
    reference's tie order is a JVM hash order that cannot be reproduced).
    """

    def __init__(
        self,
        positions: npt.NDArray[np.float64],  # (N, 2), map units
        out_offsets: npt.NDArray[
            np.integer
        ],  # (N + 1,): w's out-edges are [out_offsets[w], out_offsets[w + 1])
        edge_target: npt.NDArray[np.integer],  # (E,): heads, no self-loop, no repeated head in a row
        edge_weight: npt.NDArray[np.float64],  # (E,), map units, >= 0
        is_storage: npt.NDArray[np.bool_],  # (N,): storage spots
        *,
        crowding_penalty: float = 40.0,  # map units per robot on a waypoint: 5 robot diameters at radius 4
        max_expansions: int = 1000,
        seed: int = 0,
    ) -> None: ...
    def next_waypoint(self, current: int, destination: int, carrying: bool) -> int:
        """The first waypoint after ``current`` on the route the search finds to ``destination``.

        Best-first on cost plus estimate, the estimate being the straight line to ``destination`` plus
        ``crowding_penalty`` per robot on the node (none at ``destination``); an open node is replaced when
        its old cost plus estimate exceeds the new cost; with ``carrying``, storage spots other than
        ``destination`` are never entered. Returns ``current`` when it is ``destination``, and
        ``NO_WAYPOINT`` when ``destination`` is unreachable (or ``max_expansions`` is 0); after
        ``max_expansions`` expansions, the first step towards the node taken next. ValueError if an index is
        not a waypoint.
        """
    def nearest(self, x: float, y: float) -> int:
        """The waypoint nearest to (x, y), the first in waypoint order on a tie; ValueError if not finite."""
    def add_robot(self, waypoint: int) -> None:
        """One more robot has ``waypoint`` as its current waypoint."""
    def remove_robot(self, waypoint: int) -> None:
        """One robot fewer; ValueError if the count is 0."""
    def set_robot_count(self, waypoint: int, count: int) -> None:
        """Set the count (>= 0)."""
    def clear_robot_counts(self) -> None: ...
    def is_storage(self, waypoint: int) -> bool: ...
    @property
    def robot_counts(self) -> npt.NDArray[np.int32]: ...  # (N,), read-only view
    @property
    def tie_priority(self) -> npt.NDArray[np.int32]: ...  # (N,), a permutation; the lower is taken first
    @property
    def waypoint_count(self) -> int: ...
    @property
    def edge_count(self) -> int: ...
    @property
    def crowding_penalty(self) -> float: ...  # map units per robot
    @property
    def max_expansions(self) -> int: ...
    @property
    def seed(self) -> int: ...
