// The fleet stepper: advances every robot with the reference's kinematics and runs the per-robot
// controllers (move, drive, hold, evade) held in the kernel, so Python is called per event only.
//
// One step, read top to bottom (alphabet-soup reference, sections 3, 4, 7, 9):
//   1. choose its length: a fixed dt, or the reference's step to the earliest robot or caller event,
//      clamped to [min_step, max_step]; the clock moves to the step's end, when the robots act;
//   2. bring the neighbour lists up to date (NeighbourLists: rebuilt every few steps);
//   3. for each robot in index order (Gauss-Seidel: it sees the moves of robots before it):
//        a. skip it while it is frozen by a collision penalty;
//        b. move it: velocity follows the target velocity its last act set, within max speed and max
//           accel * step, the Euler-integrated move is validated against walls, robots and (when carrying)
//           buckets, and a rejected move freezes the robot for the collision penalty, counts the collision
//           by cause and ends its turn; a robot at rest is validated where it stands when a setdown or a
//           placement may have made that illegal (the reference validates every move, also a zero one);
//        c. run its controller: the active manoeuvre if any, else its task command; a controller may
//           raise an event (arrived, command done, conflict, blocked);
//        d. a stopping event suspends the step right here and returns it to the caller, who may install
//           new commands; the next call resumes with this robot (re-running its controller after an
//           arrival or a finished command, so the next command acts at once);
//   4. with quadtree_wait_quirk, rebalance the reference's quadtree shapes.
//
// The implementation is split by concept: fleet.cpp (construction, commands, the step loop and its length),
// fleet_motion.cpp (step 3b), fleet_controllers.cpp (3c-d: controllers, decisions, reflexes) and
// fleet_perception.cpp (what the controllers see: the cone, gaps, the look-ahead, legal positions).
#pragma once

#include "best_evade.hpp"
#include "conflicts.hpp"
#include "event.hpp"
#include "geometry.hpp"
#include "interval_books.hpp"
#include "move_rules.hpp"
#include "neighbour_lists.hpp"
#include "reference_quadtree.hpp"
#include "random.hpp"
#include "reflex.hpp"
#include "single_precision.hpp"
#include "state_features.hpp"
#include "tabular_learner.hpp"
#include "waypoint_graph.hpp"

#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

namespace ei {

/// Times within this many seconds count as equal, so that durations that are whole multiples of dt end on
/// the step they name despite rounding; advance(until) may return at a time up to this much before until.
constexpr double kTimeSlack = 1e-9;

/// Task commands: what a robot is doing for the warehouse.
enum class TaskKind : std::int8_t { kIdle = 0, kMoveTo = 1, kDrive = 2, kHold = 3, kRouteTo = 4 };
/// Manoeuvres: temporary overrides of the task command for coordination; when one ends the task resumes.
enum class ManoeuvreKind : std::int8_t { kNone = 0, kEvade = 1, kDrive = 2, kHold = 3, kProceed = 4 };

struct FleetParams {
  MapRect map;
  double dt = 1.0 / 60.0;               ///< seconds per step, when reference_steps is false
  /// The reference's time advance (section 3): each step runs to the earliest robot event (end of a block,
  /// of an acceleration, of a commitment, of a timed command) or the caller's wake time, clamped to
  /// [min_step, max_step] and cut at advance()'s until; dt is then unused.
  bool reference_steps = false;
  double min_step = 1.0 / 60.0;         ///< seconds (reference: tolerance / 3 / max speed)
  double max_step = 0.144;              ///< seconds (reference: 1.8 robot radii / max speed)
  double max_speed = 50.0;              ///< map units per second
  double max_accel = 100.0;             ///< map units per second squared
  double collision_penalty = 0.5;       ///< seconds frozen after a rejected move
  double arrival_tolerance = 2.5 / 3.0; ///< map units (reference: tolerance / 3)
  ConeRule cone;                        ///< conflict test of move_to
  BestEvadeOptions best_evade;          ///< gap seeking used by evade
  MoveRules move_rules;                 ///< the simple world's move controller, or the greedy world's driver
  /// Probabilities of the reference, drawn once per evade evaluation. With reference_steps they are used as
  /// they are; a fixed dt converts them to rates defined at reference_dt, so that halving dt leaves the
  /// per-second behaviour unchanged: p(dt) = 1 - (1 - p_ref)^(dt / reference_dt).
  double evade_wait_probability = 0.7;
  double evade_exit_probability = 0.5;
  double reference_dt = 1.0 / 60.0;
  /// The world's own commitment after a conflict, seconds: 0.25 in the simple world (reference section 9);
  /// the driver's time to cover one radius from top speed (greedy-world section 6). The stepper never reads
  /// it: a reflex carries its own duration, and a method that defers to the world (original) reads it here,
  /// so that one method config means the reference's behaviour in either world.
  double conflict_commit = 0.25;
  /// A move_to evaluated at speed exactly 0 more than this many times in a row raises kBlocked (reference
  /// section 7 step 4). The count belongs to the robot: only an evaluation at non-zero speed resets it.
  int stuck_evaluations = 3;
  /// Reproduce the reference's cruise-commitment estimate, which uses the acceleration time where the
  /// deceleration time belongs (reference section 7 step 8).
  bool cruise_estimate_quirk = true;
  /// Reproduce the reference's single-precision velocities with reference steps (reference sections 3 and
  /// 4; single_precision.hpp): headings, target velocities and velocities are rounded as the reference
  /// rounds them, so braking can end a hair short of rest, and a robot cruising or evading at full speed
  /// along a heading whose rounded velocity components exceed the speed limit keeps an acceleration pending
  /// by rounding, which holds every step at min_step. A fixed dt always integrates in double precision.
  bool float_velocity_quirk = true;
  /// Reproduce the reference's evade wait test, which asks its quadtree whether the goal is occupied and so
  /// sees only the robots and buckets filed in quadtree leaves near the waiting robot (reference section 9).
  bool quadtree_wait_quirk = true;
  /// false = GoThru: robots neither block nor perceive each other, nor do the buckets they carry; carried
  /// buckets still meet stored ones.
  bool robot_interaction = true;
  bool bucket_interaction = true;  ///< false (with robot_interaction false) = nothing interacts but walls
  std::uint64_t seed = 0;
  /// Which event kinds suspend the stepper; the others are only logged. Bit k is EventKind k.
  std::uint32_t stop_mask = (1u << 0) | (1u << 1) | (1u << 2) | (1u << 3);
};

class Fleet {
 public:
  /// robot_centres: N x 2, robot_radii: N; bucket_centres: M x 2, bucket_radii: M. Headings start at 0.
  /// Throws std::invalid_argument on bad parameters or discs outside the map.
  Fleet(const FleetParams& params, const CentresRef& robot_centres, const RadiiRef& robot_radii,
        const CentresRef& bucket_centres, const RadiiRef& bucket_radii);

  // ---- commands (Python calls these per event) ----
  void move_to(int robot, const Vec2& goal, bool detect_conflicts = true);
  void drive(int robot, double heading, double speed, double duration);
  void hold(int robot, double duration);  ///< duration may be +infinity
  void idle(int robot);                   ///< clears the task command (robot brakes and stands)

  // ---- waypoint routes (the greedy world, docs/greedy-world.md sections 3-6) ----
  /// Attach a waypoint graph (nullptr detaches it). The fleet does not own it; it must outlive the fleet or be
  /// detached first. Every robot's current waypoint is cleared (leaving the old graph's counts), and from then
  /// on the fleet keeps the graph's robot counts for its robots. `positions` are the graph's waypoint
  /// positions, N x 2, the very ones it was built with (WaypointGraph does not expose them). Throws while a
  /// robot has a route_to command.
  void set_waypoint_graph(WaypointGraph* graph, const CentresRef& positions);
  /// Drive along the graph to waypoint `destination`, one waypoint at a time: the robot's current waypoint is
  /// kept (it is snapped to the nearest waypoint when missing), each arrival at it, within tolerance and at
  /// rest, asks the graph for the next one, and kArrived is raised only at the destination. Needs a graph.
  void route_to(int robot, int destination, bool detect_conflicts = true);
  const WaypointGraph* waypoint_graph() const { return graph_; }

  void begin_evade(int robot, double commit);
  void begin_drive(int robot, double heading, double speed, double duration);
  void begin_hold(int robot, double duration);
  /// The task runs with its conflict test off; its stuck rule still fires, ending the proceed (kManoeuvreDone)
  /// before the kBlocked decision.
  void begin_proceed(int robot, double duration);
  void end_manoeuvre(int robot);  ///< logs kManoeuvreDone if one was active

  void set_reflex(int robot, EventKind trigger, const Reflex& reflex);  ///< trigger: kConflict or kBlocked
  /// Install the manoeuvre a reflex describes, now, exactly as the kernel would on a conflict (same random
  /// draws): a method's respond() can then be bit-identical to its reflex even when the reflex is random.
  void apply_reflex_now(int robot, const Reflex& reflex, const Obstacle& obstacle = Obstacle{});
  /// Set a robot's latest aggression draw (NaN = none yet), to stage a scene.
  void set_aggression(int robot, double value);
  void set_heading(int robot, double heading);

  /// From now on a kernel-resident learner decides every conflict and blocked event without stopping: it
  /// learns the EI of the robot's previous choice, chooses an action in the state the features give, and
  /// applies that action's reflex for the trigger ([0] conflict, [1] blocked; none may be kAsk). The choice
  /// is logged in Event::action. Reflexes set with set_reflex are not used while a learner is installed.
  void install_learner(const LearnerParams& params, std::vector<StateFeature> features,
                       std::vector<std::array<Reflex, 2>> action_reflexes, std::uint64_t seed);
  /// The task state a kTask feature reads (the caller sets it whenever the robot's task changes).
  void set_task_state(int robot, int value);
  /// The installed learner, or nullptr.
  const TabularLearner* learner() const { return learner_ ? &learner_->table : nullptr; }

  /// Reference pickup: no bucket, speed exactly 0, centre within `reach` of the bucket's centre, bucket not carried.
  /// The robot snaps onto the bucket centre; if that position is not legal (another robot there) it fails.
  bool pickup(int robot, int bucket, double reach);
  /// Reference setdown: speed exactly 0; the bucket stays where it is. Returns false if not carrying or moving.
  bool setdown(int robot);
  /// Teleport a bucket that nobody carries (used to set up scenes); no legality check.
  void place_bucket(int bucket, const Vec2& centre);

  // ---- stepping ----
  /// Steps until a stopping event (returned) or until time >= until (returns nullopt). Every event, stopping
  /// or not, is also appended to the log.
  /// `wake` is a moment the caller must see (a station's next event): it shapes reference steps as a robot
  /// event does, and the call returns at the first step end at or after it. `checkpoint` only returns
  /// control at the first step end at or after it, without shaping any step (log drains, interrupts).
  std::optional<Event> advance(double until, double wake = std::numeric_limits<double>::infinity(),
                               double checkpoint = std::numeric_limits<double>::infinity());
  /// Moves the log out (the fleet's log is empty afterwards).
  std::vector<Event> drain_log();
  /// The log so far, and emptying it while keeping its storage: a caller that copies the events out every
  /// few simulated seconds (the bindings) spares the stepper regrowing, and page-faulting, a fresh log.
  const std::vector<Event>& log() const { return log_; }
  void clear_log() { log_.clear(); }

  // ---- queries ----
  /// Would robot `robot` be legal at `p` (inside the map, not touching another interacting robot, and when
  /// carrying, its bucket not touching another bucket)?
  bool is_position_free(int robot, const Vec2& p) const;
  double best_evade_heading_of(int robot) const;
  Obstacle cone_obstacle_of(int robot) const;
  std::uint64_t steps_taken() const { return steps_; }

  // ---- state (read by the bindings as numpy views) ----
  int robot_count() const { return static_cast<int>(robot_radii_.size()); }
  int bucket_count() const { return static_cast<int>(bucket_radii_.size()); }
  double time() const { return time_; }
  const FleetParams& params() const { return params_; }

  using Int8Vector = Eigen::Matrix<std::int8_t, Eigen::Dynamic, 1>;
  using Int32Vector = IndexVector;
  using Counts = Eigen::Matrix<std::int64_t, Eigen::Dynamic, 3, Eigen::RowMajor>;
  const Centres& positions() const { return positions_; }
  const Centres& velocities() const { return velocities_; }
  const Eigen::VectorXd& headings() const { return headings_; }
  const Eigen::VectorXd& target_speeds() const { return target_speed_; }
  const Eigen::VectorXd& frozen_until() const { return frozen_until_; }
  const Eigen::VectorXd& distance_travelled() const { return distance_; }
  /// -inf before the first conflict or blocked decision
  const Eigen::VectorXd& last_conflict_time() const { return books_.last_decision_time(); }
  const Eigen::VectorXd& last_resume_time() const { return books_.last_resume_time(); }  ///< -inf before the first
  /// The active and passive intervals of every robot, booked as each event is logged (paper section 3).
  const IntervalBooks& interval_books() const { return books_; }
  IntervalBooks& interval_books() { return books_; }
  const Counts& collisions() const { return collisions_; }  ///< per robot: by robot, bucket, wall
  const Int32Vector& carrying() const { return carrying_; }
  const Int8Vector& task_kinds() const { return task_kind_; }
  const Int8Vector& manoeuvre_kinds() const { return manoeuvre_kind_; }
  const Centres& goals() const { return goal_; }
  const Centres& bucket_positions() const { return bucket_positions_; }
  const Int32Vector& bucket_carriers() const { return bucket_carrier_; }
  const Eigen::VectorXd& robot_radii() const { return robot_radii_; }
  const Eigen::VectorXd& aggression() const { return aggression_; }  ///< latest draws, NaN before the first
  const Eigen::VectorXd& frustrations() const { return frustration_; }  ///< move_to frustration, in [0, 1)
  const Eigen::VectorXd& bucket_radii() const { return bucket_radii_; }
  /// Per robot the waypoint it drives to or stands at (-1 = none; always -1 without a graph).
  const Int32Vector& current_waypoints() const { return current_waypoint_; }
  /// Per robot the destination of its route_to command (-1 = none, also for every other command).
  const Int32Vector& route_destinations() const { return route_destination_; }

 private:
  enum class Outcome { kContinue, kStop };
  static QueryReach query_reach(const FleetParams& p, const RadiiRef& robot_radii, Eigen::Index robot_count,
                                const RadiiRef& bucket_radii, Eigen::Index bucket_count);
  FleetDiscs discs() const {
    return {positions_, robot_radii_, bucket_positions_, bucket_radii_, carrying_, bucket_carrier_};
  }
  // Called before every query; inline so that the common case (nothing to rebuild) costs one test.
  void ensure_neighbours() const {
    if (lists_.stale()) lists_.rebuild(discs(), step_);
  }
  /// The length of the reference step that would start now, s, given the caller's until and wake times.
  double step_length(double until, double wake) const;
  double acceleration_gap_squared(int robot) const;
  double acceleration_end(int robot) const;
  /// With single_precision_, records the reference's acceleration event after a target or heading change.
  void target_changed(int robot);
  double timed_event_of(int robot) const;
  /// The carrier's stored-bucket queries (NeighbourLists::any_listed_bucket) during its turn.
  template <class Predicate>
  bool any_listed_bucket(int robot, Predicate&& pred) const {
    // During its turn the carrier's list was made current by begin_turn; otherwise check it now.
    if (robot != turn_carrier_) refresh_bucket_list(robot);
    return lists_.any_listed_bucket(robot, bucket_carrier_, pred);
  }
  /// Makes the carrier's stored-bucket list current; the FleetDiscs view is made only to remake it.
  void refresh_bucket_list(int robot) const {
    if (!lists_.bucket_list_serves(robot, row_of(positions_, robot))) lists_.bucket_list_of(robot, discs());
  }
  template <class Visit>
  bool any_near(int robot, Visit&& visit, int bands = NeighbourLists::kAllBands) const {
    return lists_.any_near(robot, visit, bands);
  }
  void open_step(double until, double wake);
  template <bool kSinglePrecision>
  Outcome run_turns();  ///< kStop: a stopping event is pending_ and the turn is suspended
  void close_step();
  void begin_turn(int robot);
  Event end_turn();  ///< a stopping event ends the running turn: returns pending_
  Outcome run_controller(int robot);
  Outcome controller_move_to(int robot, bool suppress_conflicts);
  /// The conflict test and the stuck rule; true when one decided (the evaluation ends with `outcome`).
  bool evade_test(int robot, double speed, bool suppress_conflicts, Outcome& outcome);
  /// At the move's target, at rest: the task is done (kArrived), or a route goes on to its next waypoint.
  Outcome arrive(int robot);
  /// The radius within which the move controller looks for anything before testing for conflicts.
  double lookahead_radius(int robot, double speed);
  /// With stale_horizon_quirk: the reference's minimum pending event time, refreshed when anything is pending.
  double pending_event_minimum(int robot);
  void set_current_waypoint(int robot, int waypoint);
  Outcome controller_evade(int robot);
  Outcome raise(int robot, EventKind kind, ObjectKind other_kind, std::int32_t other);
  /// Every event is logged here, so the interval books see exactly what the log says.
  void log_event(const Event& event) {
    log_.push_back(event);
    books_.record(event);
  }
  Outcome decide(int robot, EventKind trigger, const Obstacle& obstacle);
  void decide_by_learner(int robot, EventKind trigger, const Obstacle& obstacle);
  void apply_reflex(int robot, const Reflex& reflex, const Obstacle& obstacle);
  bool proceeds_by_aggression(int robot, int other);
  /// kSinglePrecision: the reference's single-precision arithmetic (single_precision.hpp).
  template <bool kSinglePrecision>
  Outcome integrate(int robot, bool& rejected);  ///< rejected: the move was illegal (the robot does not act)
  /// The rejection of a move (or of standing still where the robot is): stop, freeze, count, raise.
  Outcome reject_move(int robot, ObjectKind blocker, std::int32_t other, bool& rejected);
  /// A robot at rest re-validated where it stands (see revalidate_).
  Outcome stand(int robot, bool& rejected);
  /// Marks the carriers whose bucket overlaps bucket `bucket` where it now lies, stored.
  void mark_overlapped_carriers(int bucket);
  Vec2 limited_target(int robot) const;  ///< the target velocity within the speed limit
  Vec2 single_limited_target(int robot) const;  ///< the same in single precision, remembered per robot
  /// keep_commitment: the commitment the manoeuvre set lasts on into the task (MoveRules::evade_renews_commitment).
  Outcome finish_manoeuvre(int robot, bool keep_commitment = false);
  Outcome run_task(int robot, bool suppress_conflicts);
  ObjectKind move_blocker(int robot, const Vec2& centre, std::int32_t* other) const;
  // Inline for the same reason; only the failure (building the message) is out of line.
  void check_robot(int robot) const {
    if (robot < 0 || robot >= robot_count()) robot_out_of_range(robot);
  }
  [[noreturn]] void robot_out_of_range(int robot) const;
  void check_bucket(int bucket) const;
  void clear_manoeuvre_state(int robot);
  void point(int robot, double heading);
  bool anything_visible(int robot, double radius) const;
  bool evade_goal_free(int robot) const;
  template <class RobotCounts, class BucketCounts>
  bool position_free_among(int robot, const Vec2& p, RobotCounts&& robot_counts, BucketCounts&& bucket_counts) const;

  FleetParams params_;
  Random random_;
  ReferenceQuadtree robot_tree_, bucket_tree_;  // the reference's quadtree shapes (quadtree_wait_quirk)
  double time_ = 0.0;         // end of the open (or last) step: when its robots act
  std::uint64_t steps_ = 0;   // completed steps
  int cursor_ = 0;            // next robot of the open step
  bool step_open_ = false;    // a step has started and not all robots have moved
  int suspended_ = -1;        // robot whose controller raised the stopping event
  bool suspended_skip_controller_ = false;  // decisions resume at motion; arrivals re-run the controller
  Event pending_{};
  std::vector<Event> log_;
  IntervalBooks books_;
  double cos_half_angle_ = 1.0;  // of the cone rule, for every cone test
  double step_ = 0.0;              // length of the open (or last) step, s
  double wait_probability_ = 0.0, exit_probability_ = 0.0;  // per step of dt

  Eigen::VectorXd robot_radii_, bucket_radii_;
  double max_robot_radius_ = 0.0, max_bucket_radius_ = 0.0;
  Centres positions_, velocities_, goal_, bucket_positions_;
  Centres heading_dir_;  // (cos, sin) of headings_, kept in step by point()
  // float_velocity_quirk with reference steps: velocities follow the reference's single-precision arithmetic.
  bool single_precision_ = false;
  Centres single_dir_;  // (cos, sin) of the heading as the reference stores it (single_precision_ only)
  // single_precision_ only: per robot the target speed and direction last used and the limited target
  // velocity made of them. Both change only when the robot decides, while every step of a moving robot
  // needs the velocity, and making it takes eight single-precision round trips.
  mutable Eigen::Matrix<double, Eigen::Dynamic, 5, Eigen::RowMajor> single_target_memo_;
  // single_precision_ only: when the robot's acceleration ends, as the reference fixes it whenever the target
  // changes (the rounded distance to the unlimited target over the acceleration). In double precision it is
  // the same moment whenever measured, so it is recomputed instead; in single precision it is not, and the
  // last step of an acceleration (whether braking leaves a residue) depends on it.
  Eigen::VectorXd acceleration_until_;
  Eigen::VectorXd headings_, target_speed_, frozen_until_, distance_;
  // When a robot's acceleration would have ended had its move not been rejected: the reference keeps that
  // moment as a pending event after the collision has stopped the robot.
  Eigen::VectorXd interrupted_acceleration_end_;
  Counts collisions_;
  Int32Vector carrying_, bucket_carrier_;
  Int8Vector task_kind_, manoeuvre_kind_;
  // task command state
  std::vector<bool> detect_conflicts_;
  Eigen::VectorXd task_heading_, task_speed_, task_end_, frustration_, cruise_until_;
  std::vector<int> stuck_count_;  // consecutive move_to evaluations at speed 0 (reference section 7 step 4)
  // Waypoint routes: the attached graph (not owned), its waypoint positions, and per robot its current
  // waypoint and its route's destination (-1 = none).
  WaypointGraph* graph_ = nullptr;
  Centres graph_positions_;
  Int32Vector current_waypoint_, route_destination_;
  // stale_horizon_quirk: per robot the reference's last minimum pending event time (its minUntil).
  Eigen::VectorXd last_min_until_;
  // The reference validates every move, also the zero move of a robot at rest, so a robot standing where it
  // may no longer stand is rejected, step after step, and never acts. Only a setdown or a placement can make
  // a resting robot's position illegal (a carried bucket overlapping one that becomes stored, as under
  // GoThru); the robots it may have done this to are marked here and validated at rest until legal again.
  std::vector<std::uint8_t> revalidate_;
  // manoeuvre state
  Eigen::VectorXd man_heading_, man_speed_, man_end_;
  Eigen::VectorXd aggression_;
  std::vector<std::array<Reflex, 2>> reflexes_;  // [0] conflict, [1] blocked
  struct KernelLearner {
    TabularLearner table;
    std::vector<StateFeature> features;
    std::vector<std::array<Reflex, 2>> reflexes;  // per action: [0] conflict, [1] blocked
    int task_values;  // size of the kTask feature, 0 without one
  };
  std::optional<KernelLearner> learner_;
  std::vector<int> task_state_;

  mutable NeighbourLists lists_;  // rebuilt lazily by const queries, hence mutable
  // The carrier whose turn of the step is running, its bucket list checked at the start of the turn: its
  // position, the grid and the reach hold still until its move, so its queries skip the check (-1 = none).
  int turn_carrier_ = -1;
  /// Gap-seeking obstacles with the rank that breaks bearing ties: robots, then buckets, each by index,
  /// then walls west, east, south, north.
  struct RankedGap {
    GapObstacle obstacle;
    std::int32_t group;
    std::int32_t index;
  };
  mutable std::vector<RankedGap> scratch_ranked_;
  mutable std::vector<GapObstacle> scratch_gaps_;
};

}  // namespace ei
