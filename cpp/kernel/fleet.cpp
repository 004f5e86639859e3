// Fleet, part 1: construction, the commands Python gives per event, and the step loop (advance).
#include "fleet.hpp"

#include "angles.hpp"
#include "require.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace ei {
namespace {

bool finite(double x) { return std::isfinite(x); }

// Converts a per-step probability defined at reference_dt into the probability for a step of dt, so that
// the expected waiting time in seconds does not depend on the step length.
double rescale_probability(double p, double dt, double reference_dt) {
  if (p <= 0.0) return 0.0;
  if (p >= 1.0) return 1.0;
  return 1.0 - std::pow(1.0 - p, dt / reference_dt);
}

const FleetParams& validated(const FleetParams& p) {
  require(finite(p.map.width) && p.map.width > 0.0, "width must be a finite number > 0");
  require(finite(p.map.height) && p.map.height > 0.0, "height must be a finite number > 0");
  if (p.reference_steps) {
    require(finite(p.min_step) && p.min_step > 0.0, "min_step must be a finite number > 0 (seconds)");
    require(finite(p.max_step) && p.max_step >= p.min_step, "max_step must be finite and >= min_step (seconds)");
  } else {
    require(finite(p.dt) && p.dt > 0.0, "dt must be a finite number > 0 (seconds)");
  }
  require(finite(p.max_speed) && p.max_speed > 0.0, "max_speed must be a finite number > 0");
  require(finite(p.max_accel) && p.max_accel > 0.0, "max_accel must be a finite number > 0");
  require(finite(p.collision_penalty) && p.collision_penalty >= 0.0, "collision_penalty must be >= 0");
  require(finite(p.arrival_tolerance) && p.arrival_tolerance > 0.0, "arrival_tolerance must be > 0");
  require(finite(p.cone.half_angle) && p.cone.half_angle >= 0.0 && p.cone.half_angle <= M_PI,
          "cone_half_angle must be in [0, pi]");
  require(finite(p.cone.lookahead) && p.cone.lookahead >= 0.0, "cone_lookahead must be >= 0");
  require(finite(p.best_evade.radius) && p.best_evade.radius > 0.0, "evade_radius must be > 0");
  require(p.evade_wait_probability >= 0.0 && p.evade_wait_probability <= 1.0,
          "evade_wait_probability must be in [0, 1]");
  require(p.evade_exit_probability > 0.0 && p.evade_exit_probability <= 1.0,
          "evade_exit_probability must be in (0, 1] (0 would trap robots in evade forever)");
  require(finite(p.reference_dt) && p.reference_dt > 0.0, "reference_dt must be > 0");
  require(finite(p.conflict_commit) && p.conflict_commit >= 0.0, "conflict_commit must be a finite number >= 0");
  require(p.stuck_evaluations >= 0, "stuck_evaluations must be >= 0");
  require(finite(p.move_rules.lookahead_floor_radii) && p.move_rules.lookahead_floor_radii >= 0.0,
          "lookahead_floor_radii must be a finite number >= 0 (robot radii)");
  require(finite(p.move_rules.horizon_floor) && p.move_rules.horizon_floor >= 0.0,
          "horizon_floor must be a finite number >= 0 (seconds)");
  require(p.stop_mask < (1u << kEventKinds), "stop_mask has bits beyond the event kinds");
  return p;
}

double nominal_step_of(const FleetParams& p) { return p.reference_steps ? p.min_step : p.dt; }

}  // namespace

// Checks the discs' radii, which the neighbour lists' reach is made of, before the lists are built.
QueryReach Fleet::query_reach(const FleetParams& p, const RadiiRef& robot_radii, Eigen::Index robot_count,
                              const RadiiRef& bucket_radii, Eigen::Index bucket_count) {
  require(robot_radii.size() == robot_count, "robot_radii must have one entry per robot centre");
  require(bucket_radii.size() == bucket_count, "bucket_radii must have one entry per bucket centre");
  for (Eigen::Index i = 0; i < robot_radii.size(); ++i)
    require(finite(robot_radii[i]) && robot_radii[i] > 0.0, "robot_radii must be finite and > 0");
  for (Eigen::Index b = 0; b < bucket_radii.size(); ++b)
    require(finite(bucket_radii[b]) && bucket_radii[b] > 0.0, "bucket_radii must be finite and > 0");
  QueryReach reach;
  reach.lookahead = p.cone.lookahead;
  reach.evade_radius = p.best_evade.radius;
  reach.max_speed = p.max_speed;
  reach.max_robot_radius = robot_radii.size() > 0 ? robot_radii.maxCoeff() : 0.0;
  reach.max_bucket_radius = bucket_radii.size() > 0 ? bucket_radii.maxCoeff() : 0.0;
  return reach;
}

Fleet::Fleet(const FleetParams& params, const CentresRef& robot_centres, const RadiiRef& robot_radii,
             const CentresRef& bucket_centres, const RadiiRef& bucket_radii)
    : params_(validated(params)),
      random_(params.seed),
      robot_tree_(params_.map, robot_centres.rows()),
      bucket_tree_(params_.map, bucket_centres.rows()),
      lists_(params_.map, query_reach(params_, robot_radii, robot_centres.rows(), bucket_radii, bucket_centres.rows()),
             static_cast<int>(robot_centres.rows()), nominal_step_of(params_)) {
  const auto n = robot_centres.rows();
  const auto m = bucket_centres.rows();
  robot_radii_ = robot_radii;
  bucket_radii_ = bucket_radii;
  positions_ = robot_centres;
  bucket_positions_ = bucket_centres;
  for (Eigen::Index i = 0; i < n; ++i) {
    require(positions_.row(i).allFinite(), "robot_centres must be finite");
    require(disc_inside_map(row_of(positions_, i), robot_radii_[i], params_.map),
            "robot_centres: robot " + std::to_string(i) + " lies (partly) outside the map");
  }
  for (Eigen::Index b = 0; b < m; ++b) {
    require(bucket_positions_.row(b).allFinite(), "bucket_centres must be finite");
    require(disc_inside_map(row_of(bucket_positions_, b), bucket_radii_[b], params_.map),
            "bucket_centres: bucket " + std::to_string(b) + " lies (partly) outside the map");
  }
  max_robot_radius_ = n > 0 ? robot_radii_.maxCoeff() : 0.0;
  max_bucket_radius_ = m > 0 ? bucket_radii_.maxCoeff() : 0.0;

  velocities_ = Centres::Zero(n, 2);
  goal_ = positions_;
  headings_ = Eigen::VectorXd::Zero(n);
  heading_dir_ = Centres::Zero(n, 2);
  heading_dir_.col(0).setOnes();
  single_precision_ = params_.float_velocity_quirk && params_.reference_steps;
  single_dir_ = heading_dir_;
  single_target_memo_.setConstant(n, 5, std::numeric_limits<double>::quiet_NaN());  // matches nothing
  acceleration_until_ = Eigen::VectorXd::Constant(n, -std::numeric_limits<double>::infinity());
  target_speed_ = Eigen::VectorXd::Zero(n);
  frozen_until_ = Eigen::VectorXd::Constant(n, -std::numeric_limits<double>::infinity());
  interrupted_acceleration_end_ = Eigen::VectorXd::Constant(n, -std::numeric_limits<double>::infinity());
  distance_ = Eigen::VectorXd::Zero(n);
  books_ = IntervalBooks(static_cast<int>(n));
  collisions_.setZero(n, 3);
  carrying_ = Int32Vector::Constant(n, -1);
  bucket_carrier_ = Int32Vector::Constant(m, -1);
  task_kind_ = Int8Vector::Constant(n, static_cast<std::int8_t>(TaskKind::kIdle));
  manoeuvre_kind_ = Int8Vector::Constant(n, static_cast<std::int8_t>(ManoeuvreKind::kNone));
  detect_conflicts_.assign(static_cast<std::size_t>(n), true);
  task_heading_ = Eigen::VectorXd::Zero(n);
  task_speed_ = Eigen::VectorXd::Zero(n);
  task_end_ = Eigen::VectorXd::Zero(n);
  frustration_ = Eigen::VectorXd::Zero(n);
  cruise_until_ = Eigen::VectorXd::Zero(n);
  stuck_count_.assign(static_cast<std::size_t>(n), 0);
  current_waypoint_ = Int32Vector::Constant(n, -1);
  route_destination_ = Int32Vector::Constant(n, -1);
  last_min_until_ = Eigen::VectorXd::Zero(n);  // the reference's field starts at 0: in the past
  revalidate_.assign(static_cast<std::size_t>(n), 0);
  man_heading_ = Eigen::VectorXd::Zero(n);
  man_speed_ = Eigen::VectorXd::Zero(n);
  man_end_ = Eigen::VectorXd::Zero(n);
  aggression_ = Eigen::VectorXd::Constant(n, std::numeric_limits<double>::quiet_NaN());
  reflexes_.assign(static_cast<std::size_t>(n), {});
  task_state_.assign(static_cast<std::size_t>(n), 0);

  if (params_.reference_steps) {
    wait_probability_ = params_.evade_wait_probability;
    exit_probability_ = params_.evade_exit_probability;
  } else {
    wait_probability_ = rescale_probability(params_.evade_wait_probability, params_.dt, params_.reference_dt);
    exit_probability_ = rescale_probability(params_.evade_exit_probability, params_.dt, params_.reference_dt);
  }
  step_ = nominal_step_of(params_);
  cos_half_angle_ = std::cos(params_.cone.half_angle);
}

// ---------------------------------------------------------------- commands

// The messages are built only on failure: these checks sit on paths the stepper takes every step.
void Fleet::robot_out_of_range(int robot) const {
  throw std::invalid_argument("robot index " + std::to_string(robot) + " out of range [0, " +
                              std::to_string(robot_count()) + ")");
}

void Fleet::check_bucket(int bucket) const {
  if (bucket >= 0 && bucket < bucket_count()) return;
  throw std::invalid_argument("bucket index " + std::to_string(bucket) + " out of range [0, " +
                              std::to_string(bucket_count()) + ")");
}

void Fleet::move_to(int robot, const Vec2& goal, bool detect_conflicts) {
  check_robot(robot);
  require(goal.allFinite(), "move_to goal must be finite");
  task_kind_[robot] = static_cast<std::int8_t>(TaskKind::kMoveTo);
  // A move to a point leaves the robot's waypoint (docs/greedy-world.md section 5); none without a graph.
  if (current_waypoint_[robot] >= 0) set_current_waypoint(robot, -1);
  route_destination_[robot] = -1;
  goal_.row(robot) = goal.transpose();
  detect_conflicts_[static_cast<std::size_t>(robot)] = detect_conflicts;
  frustration_[robot] = 0.0;
  cruise_until_[robot] = time_;
}

void Fleet::drive(int robot, double heading, double speed, double duration) {
  check_robot(robot);
  require(finite(heading), "drive heading must be finite");
  require(finite(speed) && speed >= 0.0, "drive speed must be finite and >= 0");
  require(!std::isnan(duration) && duration >= 0.0, "drive duration must be >= 0");
  task_kind_[robot] = static_cast<std::int8_t>(TaskKind::kDrive);
  route_destination_[robot] = -1;
  task_heading_[robot] = heading;
  task_speed_[robot] = speed;
  task_end_[robot] = time_ + duration;
}

void Fleet::hold(int robot, double duration) {
  check_robot(robot);
  require(!std::isnan(duration) && duration >= 0.0, "hold duration must be >= 0 (inf allowed)");
  task_kind_[robot] = static_cast<std::int8_t>(TaskKind::kHold);
  route_destination_[robot] = -1;
  task_end_[robot] = time_ + duration;
}

void Fleet::idle(int robot) {
  check_robot(robot);
  task_kind_[robot] = static_cast<std::int8_t>(TaskKind::kIdle);
  route_destination_[robot] = -1;
}

void Fleet::clear_manoeuvre_state(int robot) {
  // A manoeuvre replaces the cruise commitment: when the task resumes it re-evaluates from scratch. The
  // stuck count is the robot's and survives (reference section 7 step 4).
  cruise_until_[robot] = time_;
}

void Fleet::begin_evade(int robot, double commit) {
  check_robot(robot);
  require(finite(commit) && commit >= 0.0, "evade commit must be finite and >= 0");
  manoeuvre_kind_[robot] = static_cast<std::int8_t>(ManoeuvreKind::kEvade);
  // The driver's stuck rule may fire during a commitment; its evade (no commitment of its own) then waits
  // for that commitment to end, as the reference's evade state does.
  const double committed_until = cruise_until_[robot];
  clear_manoeuvre_state(robot);
  if (commit == 0.0 && params_.move_rules.commitment_evade_test_only) cruise_until_[robot] = committed_until;
  if (commit > 0.0) {
    // Reference section 7 step 3: turn to the best gap, full speed, drive blindly for the commitment.
    point(robot, best_evade_heading_of(robot));
    target_speed_[robot] = params_.max_speed;
    target_changed(robot);
    cruise_until_[robot] = time_ + commit;
    frustration_[robot] = 0.0;
  }
}

void Fleet::begin_drive(int robot, double heading, double speed, double duration) {
  check_robot(robot);
  require(finite(heading), "manoeuvre heading must be finite");
  require(finite(speed) && speed >= 0.0, "manoeuvre speed must be finite and >= 0");
  require(finite(duration) && duration >= 0.0, "manoeuvre duration must be finite and >= 0");
  manoeuvre_kind_[robot] = static_cast<std::int8_t>(ManoeuvreKind::kDrive);
  clear_manoeuvre_state(robot);
  man_heading_[robot] = heading;
  man_speed_[robot] = speed;
  man_end_[robot] = time_ + duration;
  point(robot, heading);
  target_speed_[robot] = speed;
  target_changed(robot);
}

void Fleet::begin_hold(int robot, double duration) {
  check_robot(robot);
  require(finite(duration) && duration >= 0.0, "manoeuvre duration must be finite and >= 0");
  manoeuvre_kind_[robot] = static_cast<std::int8_t>(ManoeuvreKind::kHold);
  clear_manoeuvre_state(robot);
  man_end_[robot] = time_ + duration;
  target_speed_[robot] = 0.0;
  target_changed(robot);
}

void Fleet::begin_proceed(int robot, double duration) {
  check_robot(robot);
  require(finite(duration) && duration >= 0.0, "manoeuvre duration must be finite and >= 0");
  manoeuvre_kind_[robot] = static_cast<std::int8_t>(ManoeuvreKind::kProceed);
  man_end_[robot] = time_ + duration;
}

void Fleet::end_manoeuvre(int robot) {
  check_robot(robot);
  if (manoeuvre_kind_[robot] == static_cast<std::int8_t>(ManoeuvreKind::kNone)) return;
  manoeuvre_kind_[robot] = static_cast<std::int8_t>(ManoeuvreKind::kNone);
  clear_manoeuvre_state(robot);
  log_event(Event{time_, robot, EventKind::kManoeuvreDone, ObjectKind::kNone, -1});
}

void Fleet::set_reflex(int robot, EventKind trigger, const Reflex& reflex) {
  require(trigger == EventKind::kConflict || trigger == EventKind::kBlocked,
          "reflex trigger must be CONFLICT or BLOCKED");
  validate_reflex(reflex);
  const std::size_t slot = trigger == EventKind::kConflict ? 0 : 1;
  if (robot == -1) {
    for (auto& r : reflexes_) r[slot] = reflex;
    return;
  }
  check_robot(robot);
  reflexes_[static_cast<std::size_t>(robot)][slot] = reflex;
}

// Headings change rarely compared with how often they are read (every step, twice), so the unit vector is
// computed here once instead of a sincos per read.
void Fleet::point(int robot, double heading) {
  if (headings_[robot] == heading) return;
  headings_[robot] = heading;
  heading_dir_(robot, 0) = std::cos(heading);
  heading_dir_(robot, 1) = std::sin(heading);
  if (single_precision_) {
    set_row(single_dir_, robot, single_precision::direction(heading));
    target_changed(robot);
  }
}

void Fleet::target_changed(int robot) {
  if (!single_precision_) return;
  const Vec2 target = single_precision::target(target_speed_[robot], row_of(single_dir_, robot));
  acceleration_until_[robot] =
      time_ + single_precision::acceleration_time(target, row_of(velocities_, robot), params_.max_accel);
}

void Fleet::apply_reflex_now(int robot, const Reflex& reflex, const Obstacle& obstacle) {
  check_robot(robot);
  if (obstacle.kind == ObjectKind::kRobot) check_robot(obstacle.index);
  require(reflex.kind != ReflexKind::kAsk, "apply_reflex needs a manoeuvre kind, not REFLEX_ASK");
  validate_reflex(reflex);
  apply_reflex(robot, reflex, obstacle);
}

void Fleet::install_learner(const LearnerParams& params, std::vector<StateFeature> features,
                            std::vector<std::array<Reflex, 2>> action_reflexes, std::uint64_t seed) {
  require(!action_reflexes.empty() && action_reflexes.size() <= static_cast<std::size_t>(INT16_MAX),
          "a kernel learner needs between 1 and 32767 actions");
  for (const auto& pair : action_reflexes) {
    for (const auto& reflex : pair) {
      require(reflex.kind != ReflexKind::kAsk, "every action of a kernel learner needs a reflex for both triggers");
      validate_reflex(reflex);
    }
  }
  int task_values = 0;
  for (const auto& f : features) {
    if (f.kind == FeatureKind::kTask) task_values = f.size();
  }
  for (const int value : task_state_) {
    require(task_values == 0 || value < task_values, "a task state set earlier is out of the task feature's range");
  }
  const int n_states = state_count(features);
  const int n_actions = static_cast<int>(action_reflexes.size());
  learner_.emplace(KernelLearner{TabularLearner(params, robot_count(), n_states, n_actions, seed), std::move(features),
                                 std::move(action_reflexes), task_values});
}

void Fleet::set_task_state(int robot, int value) {
  check_robot(robot);
  const int limit = learner_ && learner_->task_values > 0 ? learner_->task_values : INT16_MAX;
  if (value < 0 || value >= limit) {
    throw std::invalid_argument("task state " + std::to_string(value) + " out of range [0, " + std::to_string(limit) +
                                ")");
  }
  task_state_[static_cast<std::size_t>(robot)] = value;
}

void Fleet::set_aggression(int robot, double value) {
  check_robot(robot);
  require(std::isnan(value) || (value >= 0.0 && value <= 1.0), "aggression must be in [0, 1] or NaN");
  aggression_[robot] = value;
}

void Fleet::set_heading(int robot, double heading) {
  check_robot(robot);
  require(finite(heading), "heading must be finite");
  point(robot, heading);
}

bool Fleet::pickup(int robot, int bucket, double reach) {
  check_robot(robot);
  check_bucket(bucket);
  require(finite(reach) && reach >= 0.0, "pickup reach must be finite and >= 0");
  if (carrying_[robot] >= 0 || bucket_carrier_[bucket] >= 0) return false;
  if (!velocities_.row(robot).isZero(0.0)) return false;
  const Vec2 p = row_of(positions_, robot);
  const Vec2 b = row_of(bucket_positions_, bucket);
  if ((p - b).norm() > reach) return false;
  // The reference's pickup fails when the robot cannot snap onto the bucket centre.
  if (!is_position_free(robot, b)) return false;
  positions_.row(robot) = b.transpose();
  if (params_.quadtree_wait_quirk) robot_tree_.moved(robot, b);
  carrying_[robot] = bucket;
  bucket_carrier_[bucket] = robot;
  lists_.robot_jumped();  // it may have snapped onto the bucket
  return true;            // the stored-bucket grid skips carried buckets, so it stays valid
}

bool Fleet::setdown(int robot) {
  check_robot(robot);
  const int bucket = carrying_[robot];
  if (bucket < 0 || !velocities_.row(robot).isZero(0.0)) return false;
  carrying_[robot] = -1;
  bucket_carrier_[bucket] = -1;
  lists_.bucket_set_down(bucket);
  mark_overlapped_carriers(bucket);
  return true;
}

void Fleet::mark_overlapped_carriers(int bucket) {
  if (!params_.bucket_interaction) return;
  const Vec2 stored = row_of(bucket_positions_, bucket);
  for (int j = 0; j < robot_count(); ++j) {
    const int carried = carrying_[j];
    if (carried >= 0 && discs_overlap(row_of(bucket_positions_, carried), bucket_radii_[carried], stored,
                                      bucket_radii_[bucket]))
      revalidate_[static_cast<std::size_t>(j)] = 1;
  }
}

void Fleet::place_bucket(int bucket, const Vec2& centre) {
  check_bucket(bucket);
  require(centre.allFinite(), "bucket centre must be finite");
  require(bucket_carrier_[bucket] < 0, "cannot place a bucket that is being carried");
  require(disc_inside_map(centre, bucket_radii_[bucket], params_.map), "bucket centre lies outside the map");
  bucket_positions_.row(bucket) = centre.transpose();
  if (params_.quadtree_wait_quirk) bucket_tree_.moved(bucket, centre);
  lists_.bucket_placed();
  mark_overlapped_carriers(bucket);
}

// ---------------------------------------------------------------- stepping

// The step of the header's comment, top to bottom; a stopping event suspends it inside step 3.
std::optional<Event> Fleet::advance(double until, double wake, double checkpoint) {
  require(!std::isnan(until) && !std::isnan(wake) && !std::isnan(checkpoint),
          "until, wake and checkpoint must not be NaN");
  for (;;) {
    if (!step_open_) {
      if (time_ >= std::min({until, wake, checkpoint}) - kTimeSlack) return std::nullopt;
      open_step(until, wake);
    }
    ensure_neighbours();
    const Outcome turns = single_precision_ ? run_turns<true>() : run_turns<false>();
    if (turns == Outcome::kStop) return end_turn();
    close_step();
  }
}

// Robots act at the end of the step they move in, as the reference's do: the clock moves there at once, and
// the next step's length follows from what they decide then.
void Fleet::open_step(double until, double wake) {
  step_open_ = true;
  cursor_ = 0;
  const double end = params_.reference_steps ? std::min(time_ + step_length(until, wake), until)
                                             : static_cast<double>(steps_ + 1) * params_.dt;
  step_ = end - time_;
  time_ = end;
  lists_.open_step(step_);
}

// Each robot in index order, from the cursor: it first moves with the target its last act set, then acts
// where it now is; a rejected move ends its turn (reference section 3). A stop leaves the cursor on the
// robot whose event the caller must answer; between calls no turn is running, so the caller may pick up or
// set down buckets and query any robot.
template <bool kSinglePrecision>
Fleet::Outcome Fleet::run_turns() {
  const int n = robot_count();
  for (; cursor_ < n; ++cursor_) {
    const int i = cursor_;
    if (suspended_ == i) {
      // The caller has answered the robot's event: a decision ends its turn, an arrival lets the next
      // command act at once, as the reference's state queue does.
      suspended_ = -1;
      if (suspended_skip_controller_) continue;
      begin_turn(i);
      if (run_controller(i) == Outcome::kStop) return Outcome::kStop;
      if (params_.move_rules.stale_horizon_quirk) pending_event_minimum(i);
      continue;
    }
    if (frozen_until_[i] > time_ + kTimeSlack) continue;
    begin_turn(i);
    bool rejected = false;
    const Outcome moved = integrate<kSinglePrecision>(i, rejected);
    if (rejected) {
      if (moved == Outcome::kStop) {
        ++cursor_;  // motion was the robot's last act of the step: resume with the next robot
        return Outcome::kStop;
      }
      continue;
    }
    begin_turn(i);
    if (run_controller(i) == Outcome::kStop) return Outcome::kStop;
    if (params_.move_rules.stale_horizon_quirk) pending_event_minimum(i);
  }
  return Outcome::kContinue;
}

void Fleet::close_step() {
  turn_carrier_ = -1;
  step_open_ = false;
  ++steps_;
  if (params_.quadtree_wait_quirk) {
    robot_tree_.rebalance(positions_);
    bucket_tree_.rebalance(bucket_positions_);
  }
}

// A carrier's bucket list is checked once at the start of each half of its turn (its move, its act): its
// position, the grid and the reach hold still until the next move, so its queries skip the check.
void Fleet::begin_turn(int robot) {
  turn_carrier_ = -1;
  if (carrying_[robot] >= 0 && params_.bucket_interaction) {
    refresh_bucket_list(robot);
    turn_carrier_ = robot;
  }
}

// Reference section 3: the earliest event of any robot or of the caller, clamped so that a step neither
// tunnels (max_step) nor crawls (min_step). Accelerations are compared by the squared velocity gap, so that
// one square root serves the whole fleet; the scan stops at the first event within min_step, which in a
// crowd is most steps.
double Fleet::step_length(double until, double wake) const {
  const double shortest = time_ + params_.min_step;
  const double quick_gap = params_.min_step * params_.max_accel;
  double next = std::min(until, wake);
  if (single_precision_) {
    // The reference's acceleration events as it fixed them; one still ahead by any amount counts, as in the
    // reference, which is what holds a robot at full speed along an overspeeding heading at min_step.
    for (int i = 0; i < robot_count(); ++i) {
      next = std::min(next, timed_event_of(i));
      if (acceleration_until_[i] > time_) next = std::min(next, acceleration_until_[i]);
      if (next <= shortest) return params_.min_step;
    }
    return std::max(std::min(params_.max_step, next - time_), params_.min_step);
  }
  double smallest_gap = std::numeric_limits<double>::infinity();
  for (int i = 0; i < robot_count(); ++i) {
    next = std::min(next, timed_event_of(i));
    const double gap = acceleration_gap_squared(i);
    if (gap > 0.0) smallest_gap = std::min(smallest_gap, gap);
    if (next <= shortest || smallest_gap <= quick_gap * quick_gap) return params_.min_step;
  }
  if (smallest_gap < std::numeric_limits<double>::infinity())
    next = std::min(next, time_ + std::sqrt(smallest_gap) / params_.max_accel);
  return std::max(std::min(params_.max_step, next - time_), params_.min_step);
}

// The squared gap between the (speed-limited) target velocity and the velocity; gaps below what the
// time slack can resolve count as none. A constant acceleration towards a fixed target ends at the same
// moment whether measured when the target was set or now, so nothing needs storing.
double Fleet::acceleration_gap_squared(int robot) const {
  // Standing and meant to stand: the common case of waiting robots.
  if (target_speed_[robot] == 0.0 && velocities_(robot, 0) == 0.0 && velocities_(robot, 1) == 0.0) return 0.0;
  const double gap = (limited_target(robot) - row_of(velocities_, robot)).squaredNorm();
  const double resolvable = kTimeSlack * params_.max_accel;
  return gap > resolvable * resolvable ? gap : 0.0;
}

double Fleet::acceleration_end(int robot) const {
  if (single_precision_) return acceleration_until_[robot];
  return time_ + std::sqrt(acceleration_gap_squared(robot)) / params_.max_accel;
}

// The robot's events other than the end of its acceleration: a block, a commitment, a timed command.
double Fleet::timed_event_of(int robot) const {
  const double t = time_ + kTimeSlack;
  double next = std::numeric_limits<double>::infinity();
  auto fold = [&](double at) {
    if (at > t) next = std::min(next, at);
  };
  fold(frozen_until_[robot]);
  fold(cruise_until_[robot]);
  fold(interrupted_acceleration_end_[robot]);
  const auto manoeuvre = static_cast<ManoeuvreKind>(manoeuvre_kind_[robot]);
  if (manoeuvre == ManoeuvreKind::kDrive || manoeuvre == ManoeuvreKind::kHold || manoeuvre == ManoeuvreKind::kProceed)
    fold(man_end_[robot]);
  const auto task = static_cast<TaskKind>(task_kind_[robot]);
  if (task == TaskKind::kDrive || task == TaskKind::kHold) fold(task_end_[robot]);
  return next;
}

Event Fleet::end_turn() {
  turn_carrier_ = -1;
  return pending_;
}

std::vector<Event> Fleet::drain_log() {
  std::vector<Event> out;
  out.swap(log_);
  return out;
}

}  // namespace ei
