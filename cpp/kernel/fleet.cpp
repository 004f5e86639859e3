#include "fleet.hpp"

#include "angles.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace ei {
namespace {

// A literal message: nothing is built unless the check fails (these checks sit on per-conflict paths,
// where constructing a std::string per call meant a heap allocation).
void require(bool ok, const char* message) {
  if (!ok) throw std::invalid_argument(message);
}

void require(bool ok, const std::string& message) {
  if (!ok) throw std::invalid_argument(message);
}

bool finite(double x) { return std::isfinite(x); }

// The reference keeps headings in [0, 2 pi) and velocities in single precision, and rescales a velocity
// whose rounded components exceed the speed limit. Whether full speed along `heading` does so, rounded as
// the reference rounds.
bool overspeeds_in_single_precision(double heading, double max_speed) {
  const auto direction = static_cast<float>(heading < 0.0 ? heading + 2.0 * M_PI : heading);
  const auto speed = static_cast<float>(max_speed);
  const auto x = static_cast<float>(static_cast<double>(speed) * std::cos(static_cast<double>(direction)));
  const auto y = static_cast<float>(static_cast<double>(speed) * std::sin(static_cast<double>(direction)));
  return x * x + y * y > speed * speed;
}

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
  require(p.stuck_evaluations >= 0, "stuck_evaluations must be >= 0");
  require(p.stop_mask < (1u << kEventKinds), "stop_mask has bits beyond the event kinds");
  return p;
}

// One check for every way a reflex reaches the kernel (installed for later, or applied now).
void validate_reflex(const Reflex& reflex) {
  require(finite(reflex.duration) && reflex.duration >= 0.0, "reflex duration must be finite and >= 0");
  require(finite(reflex.speed) && reflex.speed >= 0.0, "reflex speed must be finite and >= 0");
  require(finite(reflex.angle), "reflex angle must be finite");
  require(finite(reflex.spread) && reflex.spread >= 0.0, "reflex spread must be finite and >= 0");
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
  float_overspeed_.assign(static_cast<std::size_t>(n), overspeeds_in_single_precision(0.0, params_.max_speed));
  target_speed_ = Eigen::VectorXd::Zero(n);
  frozen_until_ = Eigen::VectorXd::Constant(n, -std::numeric_limits<double>::infinity());
  interrupted_acceleration_end_ = Eigen::VectorXd::Constant(n, -std::numeric_limits<double>::infinity());
  target_set_time_ = Eigen::VectorXd::Constant(n, -std::numeric_limits<double>::infinity());
  distance_ = Eigen::VectorXd::Zero(n);
  last_conflict_ = Eigen::VectorXd::Constant(n, -std::numeric_limits<double>::infinity());
  last_resume_ = Eigen::VectorXd::Constant(n, -std::numeric_limits<double>::infinity());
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
  nominal_step_ = nominal_step_of(params_);
  step_ = nominal_step_;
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
  task_heading_[robot] = heading;
  task_speed_[robot] = speed;
  task_end_[robot] = time_ + duration;
}

void Fleet::hold(int robot, double duration) {
  check_robot(robot);
  require(!std::isnan(duration) && duration >= 0.0, "hold duration must be >= 0 (inf allowed)");
  task_kind_[robot] = static_cast<std::int8_t>(TaskKind::kHold);
  task_end_[robot] = time_ + duration;
}

void Fleet::idle(int robot) {
  check_robot(robot);
  task_kind_[robot] = static_cast<std::int8_t>(TaskKind::kIdle);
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
  clear_manoeuvre_state(robot);
  if (commit > 0.0) {
    // Reference section 7 step 3: turn to the best gap, full speed, drive blindly for the commitment.
    point(robot, best_evade_heading_of(robot));
    target_speed_[robot] = params_.max_speed;
    target_set_time_[robot] = time_;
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
}

void Fleet::begin_hold(int robot, double duration) {
  check_robot(robot);
  require(finite(duration) && duration >= 0.0, "manoeuvre duration must be finite and >= 0");
  manoeuvre_kind_[robot] = static_cast<std::int8_t>(ManoeuvreKind::kHold);
  clear_manoeuvre_state(robot);
  man_end_[robot] = time_ + duration;
  target_speed_[robot] = 0.0;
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
  last_resume_[robot] = time_;
  log_.push_back(Event{time_, robot, EventKind::kManoeuvreDone, ObjectKind::kNone, -1});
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
  if (params_.float_velocity_quirk && params_.reference_steps)
    float_overspeed_[static_cast<std::size_t>(robot)] = overspeeds_in_single_precision(heading, params_.max_speed);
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
  return true;
}

void Fleet::place_bucket(int bucket, const Vec2& centre) {
  check_bucket(bucket);
  require(centre.allFinite(), "bucket centre must be finite");
  require(bucket_carrier_[bucket] < 0, "cannot place a bucket that is being carried");
  require(disc_inside_map(centre, bucket_radii_[bucket], params_.map), "bucket centre lies outside the map");
  bucket_positions_.row(bucket) = centre.transpose();
  if (params_.quadtree_wait_quirk) bucket_tree_.moved(bucket, centre);
  lists_.bucket_placed();
}

// ---------------------------------------------------------------- stepping

std::optional<Event> Fleet::advance(double until, double wake, double checkpoint) {
  require(!std::isnan(until) && !std::isnan(wake) && !std::isnan(checkpoint),
          "until, wake and checkpoint must not be NaN");
  const int n = robot_count();
  for (;;) {
    if (!step_open_) {
      if (time_ >= std::min({until, wake, checkpoint}) - kTimeSlack) return std::nullopt;
      step_open_ = true;
      cursor_ = 0;
      const double end = params_.reference_steps ? std::min(time_ + step_length(until, wake), until)
                                                 : static_cast<double>(steps_ + 1) * params_.dt;
      step_ = end - time_;
      // Robots act at the end of the step they move in, as the reference's do: the clock is there already,
      // and the next step's length follows from what they decide then.
      time_ = end;
      lists_.open_step(step_);
    }
    ensure_neighbours();
    while (cursor_ < n) {
      const int i = cursor_;
      if (suspended_ == i) {
        // The caller has answered the robot's event: a decision ends its turn, an arrival lets the next
        // command act at once, as the reference's state queue does.
        suspended_ = -1;
        if (!suspended_skip_controller_) {
          begin_turn(i);
          if (run_controller(i) == Outcome::kStop) return end_turn();
        }
        ++cursor_;
        continue;
      }
      if (frozen_until_[i] > time_ + kTimeSlack) {
        ++cursor_;
        continue;
      }
      // Each robot first moves with the target its last act set, then acts where it now is; a rejected move
      // ends its turn (reference section 3).
      begin_turn(i);
      bool rejected = false;
      const Outcome moved = integrate(i, rejected);
      if (rejected) {
        ++cursor_;
        if (moved == Outcome::kStop) return end_turn();
        continue;
      }
      begin_turn(i);
      // Between calls the caller may pick up or set down buckets and query any robot: no turn is running.
      if (run_controller(i) == Outcome::kStop) return end_turn();
      ++cursor_;
    }
    turn_carrier_ = -1;
    step_open_ = false;
    ++steps_;
    if (params_.quadtree_wait_quirk) {
      robot_tree_.rebalance(positions_);
      bucket_tree_.rebalance(bucket_positions_);
    }
  }
}

// A carrier's bucket list is checked once at the start of each half of its turn (its move, its act): its
// position, the grid and the reach hold still until the next move, so its queries skip the check.
void Fleet::begin_turn(int robot) {
  turn_carrier_ = -1;
  if (carrying_[robot] >= 0 && params_.bucket_interaction) {
    lists_.bucket_list_of(robot, discs());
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
  double smallest_gap = std::numeric_limits<double>::infinity();
  const bool rounding = params_.float_velocity_quirk;
  for (int i = 0; i < robot_count(); ++i) {
    if (rounding && pending_by_rounding(i)) return params_.min_step;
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
  Vec2 target = target_speed_[robot] * row_of(heading_dir_, robot);
  const double target_squared = target.squaredNorm();
  if (target_squared > params_.max_speed * params_.max_speed) target *= params_.max_speed / std::sqrt(target_squared);
  const double gap = (target - row_of(velocities_, robot)).squaredNorm();
  const double resolvable = kTimeSlack * params_.max_accel;
  return gap > resolvable * resolvable ? gap : 0.0;
}

double Fleet::acceleration_end(int robot) const {
  return time_ + std::sqrt(acceleration_gap_squared(robot)) / params_.max_accel;
}

// Whether the robot's reference controller sets full speed this step along a heading that overspeeds in
// single precision, which leaves an acceleration pending by rounding (float_velocity_quirk): a move or an
// evade, unblocked and uncommitted, already at its (limited) target velocity.
bool Fleet::pending_by_rounding(int robot) const {
  if (!float_overspeed_[static_cast<std::size_t>(robot)] || target_speed_[robot] != params_.max_speed) return false;
  if (target_set_time_[robot] < time_ - kTimeSlack) return false;
  const double t = time_ + kTimeSlack;
  if (frozen_until_[robot] > t || cruise_until_[robot] > t) return false;
  const auto manoeuvre = static_cast<ManoeuvreKind>(manoeuvre_kind_[robot]);
  const bool moving_to = static_cast<TaskKind>(task_kind_[robot]) == TaskKind::kMoveTo;
  if (!(manoeuvre == ManoeuvreKind::kEvade || (manoeuvre == ManoeuvreKind::kNone && moving_to))) return false;
  return acceleration_gap_squared(robot) == 0.0;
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

Fleet::Outcome Fleet::raise(int robot, EventKind kind, ObjectKind other_kind, std::int32_t other) {
  const Event event{time_, robot, kind, other_kind, other};
  log_.push_back(event);
  if ((params_.stop_mask >> static_cast<unsigned>(kind)) & 1u) {
    pending_ = event;
    suspended_ = robot;
    // A coordination decision has replaced this step's controller output; a finished task command lets the
    // next command act at once, as the reference's state queue does.
    suspended_skip_controller_ = kind == EventKind::kConflict || kind == EventKind::kBlocked;
    return Outcome::kStop;
  }
  return Outcome::kContinue;
}

Fleet::Outcome Fleet::run_controller(int robot) {
  switch (static_cast<ManoeuvreKind>(manoeuvre_kind_[robot])) {
    case ManoeuvreKind::kEvade:
      return controller_evade(robot);
    case ManoeuvreKind::kDrive:
      if (time_ >= man_end_[robot] - kTimeSlack) return finish_manoeuvre(robot);
      point(robot, man_heading_[robot]);
      target_speed_[robot] = man_speed_[robot];
      return Outcome::kContinue;
    case ManoeuvreKind::kHold:
      if (time_ >= man_end_[robot] - kTimeSlack) return finish_manoeuvre(robot);
      target_speed_[robot] = 0.0;
      return Outcome::kContinue;
    case ManoeuvreKind::kProceed:
      if (time_ >= man_end_[robot] - kTimeSlack) return finish_manoeuvre(robot);
      return run_task(robot, /*suppress_conflicts=*/true);
    case ManoeuvreKind::kNone:
      break;
  }
  return run_task(robot, false);
}

Fleet::Outcome Fleet::finish_manoeuvre(int robot) {
  manoeuvre_kind_[robot] = static_cast<std::int8_t>(ManoeuvreKind::kNone);
  clear_manoeuvre_state(robot);
  last_resume_[robot] = time_;
  if (raise(robot, EventKind::kManoeuvreDone, ObjectKind::kNone, -1) == Outcome::kStop) return Outcome::kStop;
  // The reference pops the evade state and lets the interrupted move act in the same step.
  return run_task(robot, false);
}

Fleet::Outcome Fleet::run_task(int robot, bool suppress_conflicts) {
  switch (static_cast<TaskKind>(task_kind_[robot])) {
    case TaskKind::kMoveTo:
      return controller_move_to(robot, suppress_conflicts);
    case TaskKind::kDrive:
      if (time_ >= task_end_[robot] - kTimeSlack) {
        task_kind_[robot] = static_cast<std::int8_t>(TaskKind::kIdle);
        target_speed_[robot] = 0.0;
        return raise(robot, EventKind::kCommandDone, ObjectKind::kNone, -1);
      }
      point(robot, task_heading_[robot]);
      target_speed_[robot] = task_speed_[robot];
      return Outcome::kContinue;
    case TaskKind::kHold:
      target_speed_[robot] = 0.0;
      if (time_ >= task_end_[robot] - kTimeSlack) {
        task_kind_[robot] = static_cast<std::int8_t>(TaskKind::kIdle);
        return raise(robot, EventKind::kCommandDone, ObjectKind::kNone, -1);
      }
      return Outcome::kContinue;
    case TaskKind::kIdle:
      target_speed_[robot] = 0.0;
      return Outcome::kContinue;
  }
  return Outcome::kContinue;
}

// Reference section 7, evaluated every unblocked step.
Fleet::Outcome Fleet::controller_move_to(int robot, bool suppress_conflicts) {
  const double t = time_;
  const Vec2 p = row_of(positions_, robot);
  const Vec2 velocity = row_of(velocities_, robot);
  const double speed = velocity.norm();
  const double radius = robot_radii_[robot];
  const double a = params_.max_accel;

  // 1-2: a moving robot keeps its commitment while nothing is in sight of where it can be by its next event.
  if (speed > 0.0 && cruise_until_[robot] > t + kTimeSlack) {
    const double accelerating_until = acceleration_end(robot);
    double next = cruise_until_[robot];
    if (accelerating_until > t + kTimeSlack) next = std::min(next, accelerating_until);
    const double horizon = std::max(next - t, 0.001);
    const double look = std::max(3.0 * radius, std::max(speed, target_speed_[robot]) * horizon + 2.0 * radius);
    if (!anything_visible(robot, look)) return Outcome::kContinue;
  }

  // 3: conflict test.
  if (detect_conflicts_[static_cast<std::size_t>(robot)] && !suppress_conflicts) {
    const Obstacle obstacle = cone_obstacle_of(robot);
    if (obstacle.kind != ObjectKind::kNone) {
      frustration_[robot] = 0.0;
      return decide(robot, EventKind::kConflict, obstacle);
    }
  }

  // 4: stuck rule. The count is the robot's: it outlives moves and evades, and firing does not reset it, so
  // a robot that still cannot move is stuck again at its next evaluation.
  int& stuck = stuck_count_[static_cast<std::size_t>(robot)];
  if (speed > 0.0) {
    stuck = 0;
  } else if (++stuck > params_.stuck_evaluations) {
    frustration_[robot] = 0.0;
    return decide(robot, EventKind::kBlocked, Obstacle{});
  }

  // 5: arrival.
  const Vec2 goal = row_of(goal_, robot);
  const Vec2 to_goal = goal - p;
  const double distance = to_goal.norm();
  if (distance < params_.arrival_tolerance && speed == 0.0) {
    task_kind_[robot] = static_cast<std::int8_t>(TaskKind::kIdle);
    target_speed_[robot] = 0.0;
    frustration_[robot] = 0.0;
    return raise(robot, EventKind::kArrived, ObjectKind::kNone, -1);
  }

  // 6: aiming. A robot off its line, or whose disc would leave the map at the aimed-at point, turns to the
  // goal; if moving it brakes, committed until at rest, and a robot at rest sets off along the new heading
  // at the speed it already wanted (stop, turn, go).
  const Vec2 heading_vec = row_of(heading_dir_, robot);
  const Vec2 aim = p + distance * heading_vec;
  const bool aim_on_map = aim.x() - radius >= 0.0 && aim.x() + radius <= params_.map.width &&
                          aim.y() - radius >= 0.0 && aim.y() + radius <= params_.map.height;
  // Squared distances decide unless within rounding of the tolerance, where the exact test decides.
  const double miss_squared = (aim - goal).squaredNorm(), tolerance = params_.arrival_tolerance;
  const bool off_aim = miss_squared > tolerance * tolerance * (1.0 + 1e-12) ||
                       (miss_squared >= tolerance * tolerance * (1.0 - 1e-12) && std::sqrt(miss_squared) >= tolerance);
  if (off_aim || !aim_on_map) {
    if (distance > 0.0) point(robot, std::atan2(to_goal.y(), to_goal.x()));
    if (speed > 0.0) target_speed_[robot] = 0.0;
    target_set_time_[robot] = t;
    cruise_until_[robot] = acceleration_end(robot);
    return Outcome::kContinue;
  }

  // 7: braking, committed until at rest. Every evaluation that brakes again (one with something in sight
  // during the commitment) halves frustration's distance to 1, so a robot in a crowd creeps in slowly.
  if (speed > 0.0 && speed * speed / (2.0 * a) > distance) {
    target_speed_[robot] = 0.0;
    cruise_until_[robot] = acceleration_end(robot);
    frustration_[robot] = (frustration_[robot] + 1.0) / 2.0;
    return Outcome::kContinue;
  }

  // 8: cruise towards the goal. The robot commits to the end of its acceleration if accelerating and then
  // braking fit into the distance left (at full speed both are 0: no commitment, braking is checked every
  // evaluation); otherwise to the switching time of a triangular speed profile along the heading's dominant
  // axis, which the reference's formula puts in the past (no commitment) when that component is negative.
  const double cruise = params_.max_speed * std::max(1.0 - frustration_[robot], 1.0 / 128.0);
  target_speed_[robot] = cruise;
  target_set_time_[robot] = t;
  const double accel_time = acceleration_end(robot) - t;
  const double accel_distance = speed * accel_time + 0.5 * a * accel_time * accel_time;
  // The reference estimates the braking distance with the acceleration time (quirk); the clean estimate
  // uses the braking time cruise / a. Both agree when starting from rest.
  const double decel_time = params_.cruise_estimate_quirk ? accel_time : cruise / a;
  const double brake_distance = 0.5 * a * decel_time * decel_time;
  if (accel_distance + brake_distance <= distance) {
    cruise_until_[robot] = t + accel_time;
  } else {
    const bool along_x = std::abs(heading_vec.x()) > std::abs(heading_vec.y());
    const double component = along_x ? heading_vec.x() : heading_vec.y();
    const double axis_speed = along_x ? velocity.x() : velocity.y();
    const double axis_accel = a * component;
    const double root = std::sqrt(2.0 * axis_accel * distance * component + axis_speed * axis_speed);
    cruise_until_[robot] = t + M_SQRT2 * (root - M_SQRT2 * axis_speed) / (2.0 * axis_accel);
  }
  return Outcome::kContinue;
}

Fleet::Outcome Fleet::decide(int robot, EventKind trigger, const Obstacle& obstacle) {
  // Only a proceed manoeuvre runs the task controller, so only it can get here while active: its stuck rule
  // still fires. That proceed is over; ending it first (kManoeuvreDone) keeps every decision the start of a
  // fresh active interval, as the interval books require.
  if (manoeuvre_kind_[robot] != static_cast<std::int8_t>(ManoeuvreKind::kNone)) end_manoeuvre(robot);
  if (learner_) {
    decide_by_learner(robot, trigger, obstacle);
    return Outcome::kContinue;
  }
  last_conflict_[robot] = time_;
  const Reflex& reflex = reflexes_[static_cast<std::size_t>(robot)][trigger == EventKind::kConflict ? 0 : 1];
  if (reflex.kind == ReflexKind::kAsk) return raise(robot, trigger, obstacle.kind, obstacle.index);
  log_.push_back(Event{time_, robot, trigger, obstacle.kind, obstacle.index});
  apply_reflex(robot, reflex, obstacle);
  return Outcome::kContinue;
}

// Exactly the Coordinator's decision in Python, in its order: the EI of the previous choice from this robot's
// intervals (from its previous conflict to its latest resume, and from then to now), the update, the choice
// (the learner's own random stream), then the chosen method's answer (the fleet's stream, as respond() uses).
void Fleet::decide_by_learner(int robot, EventKind trigger, const Obstacle& obstacle) {
  KernelLearner& k = *learner_;
  const double previous = last_conflict_[robot];
  const double resumed = last_resume_[robot];
  last_conflict_[robot] = time_;
  const int state = combined_state(k.features, row_of(positions_, robot), headings_[robot],
                                   task_state_[static_cast<std::size_t>(robot)]);
  const int action = k.table.decide(robot, state, resumed - previous, time_ - resumed);
  log_.push_back(Event{time_, robot, trigger, obstacle.kind, obstacle.index, static_cast<std::int16_t>(action)});
  apply_reflex(robot, k.reflexes[static_cast<std::size_t>(action)][trigger == EventKind::kConflict ? 0 : 1], obstacle);
}

// The draw order is part of the method: this robot first, then the other robot if it never drew.
bool Fleet::proceeds_by_aggression(int robot, int other) {
  const double mine = random_.uniform();
  aggression_[robot] = mine;
  double theirs = aggression_[other];
  if (std::isnan(theirs)) {
    theirs = random_.uniform();
    aggression_[other] = theirs;
  }
  return mine > theirs || (mine == theirs && robot < other);
}

void Fleet::apply_reflex(int robot, const Reflex& reflex, const Obstacle& obstacle) {
  switch (reflex.kind) {
    case ReflexKind::kAggression:
      if (obstacle.kind == ObjectKind::kRobot && proceeds_by_aggression(robot, obstacle.index)) {
        begin_proceed(robot, reflex.duration);
      } else {
        begin_drive(robot, wrap_angle(headings_[robot] + M_PI), reflex.speed, reflex.duration);
      }
      break;
    case ReflexKind::kEvade:
      begin_evade(robot, reflex.duration);
      break;
    case ReflexKind::kDriveRelative: {
      double angle = headings_[robot] + reflex.angle;
      if (reflex.spread > 0.0) angle += random_.uniform(-reflex.spread, reflex.spread);
      begin_drive(robot, wrap_angle(angle), reflex.speed, reflex.duration);
      break;
    }
    case ReflexKind::kDriveAbsolute:
      begin_drive(robot, reflex.angle, reflex.speed, reflex.duration);
      break;
    case ReflexKind::kDriveBestEvade:
      begin_drive(robot, best_evade_heading_of(robot), reflex.speed, reflex.duration);
      break;
    case ReflexKind::kHold:
      begin_hold(robot, reflex.duration);
      break;
    case ReflexKind::kProceed:
      begin_proceed(robot, reflex.duration);
      break;
    case ReflexKind::kAsk:
      break;
  }
}

// Reference section 9, evaluated every unblocked step.
Fleet::Outcome Fleet::controller_evade(int robot) {
  if (time_ < cruise_until_[robot] - kTimeSlack) return Outcome::kContinue;
  const bool moving_to = task_kind_[robot] == static_cast<std::int8_t>(TaskKind::kMoveTo);
  const bool target_free = !moving_to || evade_goal_free(robot);
  if (!target_free && random_.bernoulli(wait_probability_)) return Outcome::kContinue;
  target_speed_[robot] = params_.max_speed;
  target_set_time_[robot] = time_;
  point(robot, best_evade_heading_of(robot));
  if (random_.bernoulli(exit_probability_)) return finish_manoeuvre(robot);
  return Outcome::kContinue;
}

ObjectKind Fleet::move_blocker(int robot, const Vec2& centre, std::int32_t* other) const {
  const double radius = robot_radii_[robot];
  const int bucket = carrying_[robot];
  const Vec2& bucket_centre = centre;  // a carried bucket sits on its robot's centre
  auto wall_hit = [&](const Vec2& c, double r) -> std::int32_t {
    if (c.x() - r < 0.0) return static_cast<std::int32_t>(Wall::kWest);
    if (c.x() + r > params_.map.width) return static_cast<std::int32_t>(Wall::kEast);
    if (c.y() - r < 0.0) return static_cast<std::int32_t>(Wall::kSouth);
    if (c.y() + r > params_.map.height) return static_cast<std::int32_t>(Wall::kNorth);
    return -1;
  };
  std::int32_t wall = wall_hit(centre, radius);
  if (wall < 0 && bucket >= 0) wall = wall_hit(bucket_centre, bucket_radii_[bucket]);
  if (wall >= 0) {
    *other = wall;
    return ObjectKind::kWall;
  }
  // The first overlap found ends the test; lists and cells are visited in a fixed order, so which disc is
  // reported is deterministic. Robots count before buckets, as in the reference.
  std::int32_t hit = -1;
  if (params_.robot_interaction && any_near(
                                       robot,
                                       [&](std::int32_t j) {
                                         if (!discs_overlap(centre, radius, row_of(positions_, j), robot_radii_[j]))
                                           return false;
                                         hit = j;
                                         return true;
                                       },
                                       NeighbourLists::kTouchBand)) {
    *other = hit;
    return ObjectKind::kRobot;
  }
  if (bucket >= 0 && params_.bucket_interaction) {
    const double br = bucket_radii_[bucket];
    auto touches = [&](std::int32_t k) {
      if (!discs_overlap(bucket_centre, br, row_of(bucket_positions_, k), bucket_radii_[k])) return false;
      hit = k;
      return true;
    };
    // Under GoThru a carried bucket rides with its robot through the others, and through their buckets.
    if ((params_.robot_interaction &&
         any_near(robot, [&](std::int32_t j) { return carrying_[j] >= 0 && touches(carrying_[j]); }, NeighbourLists::kTouchBand)) ||
        any_listed_bucket(robot, touches)) {
      *other = hit;
      return ObjectKind::kBucket;
    }
  }
  *other = -1;
  return ObjectKind::kNone;
}

// Reference section 4: the velocity follows the target within the limits; an illegal move is rejected.
Fleet::Outcome Fleet::integrate(int robot, bool& rejected) {
  // A robot at rest that is told to stay at rest: the common case of waiting robots, and a no-op below.
  if (target_speed_[robot] == 0.0 && velocities_(robot, 0) == 0.0 && velocities_(robot, 1) == 0.0) {
    set_row(velocities_, robot, Vec2::Zero());  // -0.0 becomes +0.0, as the full path does
    return Outcome::kContinue;
  }
  const double dt = step_;
  // Both limits below are tested on squared norms first, with a margin far above rounding: a square root
  // is taken only near or over a limit, where the exact test decides as before.
  constexpr double kSafelyBelow = 1.0 - 1e-12;
  Vec2 target = target_speed_[robot] * row_of(heading_dir_, robot);
  const double speed_floor = params_.max_speed * kSafelyBelow;
  if (target.squaredNorm() >= speed_floor * speed_floor) {
    const double target_norm = target.norm();
    if (target_norm > params_.max_speed) target *= params_.max_speed / target_norm;
  }
  Vec2 velocity = row_of(velocities_, robot);
  const Vec2 change = target - velocity;
  const double change_limit = params_.max_accel * dt;
  // A change over the limit by rounding alone reaches the target exactly: braking must end at speed 0
  // exactly, because arrival and pickup test for it.
  const double change_cap = change_limit * (1.0 + 1e-9);
  const double change_floor = change_cap * kSafelyBelow;
  const double change_squared = change.squaredNorm();
  const double change_norm = change_squared >= change_floor * change_floor ? std::sqrt(change_squared) : 0.0;
  if (change_norm > change_cap) {
    velocity += change * (change_limit / change_norm);
  } else {
    velocity = target;
  }
  if (velocity.isZero(0.0)) {
    set_row(velocities_, robot, Vec2::Zero());
    return Outcome::kContinue;
  }
  const Vec2 from = row_of(positions_, robot);
  const Vec2 to = from + velocity * dt;
  std::int32_t other = -1;
  const ObjectKind blocker = move_blocker(robot, to, &other);
  if (blocker != ObjectKind::kNone) {
    rejected = true;
    // The reference set that moment at the robot's last act, at the start of this step.
    interrupted_acceleration_end_[robot] =
        time_ - step_ + std::sqrt(acceleration_gap_squared(robot)) / params_.max_accel;
    set_row(velocities_, robot, Vec2::Zero());
    target_speed_[robot] = 0.0;
    frozen_until_[robot] = time_ + params_.collision_penalty;
    const int cause = blocker == ObjectKind::kRobot ? 0 : blocker == ObjectKind::kBucket ? 1 : 2;
    ++collisions_(robot, cause);
    const Outcome outcome = raise(robot, EventKind::kCollided, blocker, other);
    // Motion is this robot's last act of the step, so a stop here resumes with the next robot.
    if (outcome == Outcome::kStop) suspended_ = -1;
    return outcome;
  }
  set_row(velocities_, robot, velocity);
  set_row(positions_, robot, to);
  if (params_.quadtree_wait_quirk) robot_tree_.moved(robot, to);
  distance_[robot] += (to - from).norm();
  const int bucket = carrying_[robot];
  if (bucket >= 0) {
    set_row(bucket_positions_, bucket, to);
    if (params_.quadtree_wait_quirk) bucket_tree_.moved(bucket, row_of(bucket_positions_, bucket));
  }
  return Outcome::kContinue;
}

// ---------------------------------------------------------------- queries


bool Fleet::is_position_free(int robot, const Vec2& p) const {
  auto every = [](const Vec2&) { return true; };
  return position_free_among(robot, p, every, every);
}

// Reference section 9's wait test. The reference asks its quadtree, which from where the robot stands sees
// only the discs filed near it (quadtree_wait_quirk); without the quirk every disc counts.
bool Fleet::evade_goal_free(int robot) const {
  const Vec2 goal = row_of(goal_, robot);
  if (!params_.quadtree_wait_quirk) return is_position_free(robot, goal);
  const Vec2 at = row_of(positions_, robot);
  const double robot_lenience = 4.0 * robot_radii_[robot];
  const int bucket = carrying_[robot];
  const Vec2 bucket_at = bucket >= 0 ? row_of(bucket_positions_, bucket) : at;
  const double bucket_lenience = bucket >= 0 ? 4.0 * bucket_radii_[bucket] : 0.0;
  return position_free_among(
      robot, goal, [&](const Vec2& c) { return robot_tree_.reaches(at, robot_lenience, c); },
      [&](const Vec2& c) { return bucket_tree_.reaches(bucket_at, bucket_lenience, c); });
}

template <class RobotCounts, class BucketCounts>
bool Fleet::position_free_among(int robot, const Vec2& p, RobotCounts&& robot_counts,
                                BucketCounts&& bucket_counts) const {
  check_robot(robot);
  ensure_neighbours();
  const double radius = robot_radii_[robot];
  if (!disc_inside_map(p, radius, params_.map)) return false;
  // `p` may be anywhere, so this asks the grids rather than the robot's list.
  if (params_.robot_interaction && lists_.robot_grid().any_candidate(p, radius + max_robot_radius_ + lists_.pad(), [&](std::int32_t j) {
        return j != robot && discs_overlap(p, radius, row_of(positions_, j), robot_radii_[j]) &&
               robot_counts(row_of(positions_, j));
      })) {
    return false;
  }
  const int bucket = carrying_[robot];
  if (bucket < 0 || !params_.bucket_interaction) return true;
  const Vec2& c = p;  // where its bucket would be
  const double br = bucket_radii_[bucket];
  if (!disc_inside_map(c, br, params_.map)) return false;
  auto touches = [&](std::int32_t k) {
    return discs_overlap(c, br, row_of(bucket_positions_, k), bucket_radii_[k]) &&
           bucket_counts(row_of(bucket_positions_, k));
  };
  if (lists_.any_stored_bucket(c, br + max_bucket_radius_, discs(), touches)) return false;
  return !params_.robot_interaction || !lists_.robot_grid().any_candidate(c, br + max_bucket_radius_ + lists_.pad(), [&](std::int32_t j) {
    return j != robot && carrying_[j] >= 0 && touches(carrying_[j]);
  });
}

bool Fleet::anything_visible(int robot, double radius) const {
  const Vec2 p = row_of(positions_, robot);
  const int own = carrying_[robot];
  const bool buckets = own >= 0 && params_.bucket_interaction;
  auto within = [&](const Vec2& c, double r) { return (c - p).squaredNorm() <= (radius + r) * (radius + r); };
  auto robot_seen = [&](std::int32_t j) {
    return params_.robot_interaction && within(row_of(positions_, j), robot_radii_[j]);
  };
  auto carried_seen = [&](std::int32_t j) {
    const int b = buckets && params_.robot_interaction ? carrying_[j] : -1;
    return b >= 0 && within(row_of(bucket_positions_, b), bucket_radii_[b]);
  };
  auto stored_seen = [&](std::int32_t k) { return within(row_of(bucket_positions_, k), bucket_radii_[k]); };
  // The list holds every robot within the lists' core reach, and in a crowd something is nearly always there: look
  // at it first, and beyond it only when the look reaches further.
  if (any_near(robot, [&](std::int32_t j) { return robot_seen(j) || carried_seen(j); })) return true;
  const double widest =
      radius + std::max(max_robot_radius_, buckets ? max_bucket_radius_ : 0.0);
  if (widest > lists_.core_reach()) {
    // A committed cruise can look beyond the lists; then the grid, or a scan of every robot when the
    // look covers more cells than there are robots.
    const double reach = widest + lists_.pad();
    const double cells_per_side = 2.0 * reach / lists_.robot_grid().cell_size() + 1.0;
    auto seen = [&](std::int32_t j) { return j != robot && (robot_seen(j) || carried_seen(j)); };
    if (cells_per_side * cells_per_side > static_cast<double>(robot_count())) {
      for (std::int32_t j = 0; j < robot_count(); ++j)
        if (seen(j)) return true;
    } else if (lists_.robot_grid().any_candidate(p, reach, seen)) {
      return true;
    }
  }
  if (!buckets) return false;
  if (radius + max_bucket_radius_ <= lists_.bucket_reach()) return any_listed_bucket(robot, stored_seen);
  return lists_.any_stored_bucket(p, radius + max_bucket_radius_, discs(), stored_seen);
}

double Fleet::best_evade_heading_of(int robot) const {
  check_robot(robot);
  ensure_neighbours();
  const Vec2 p = row_of(positions_, robot);
  const double radius = params_.best_evade.radius;
  std::vector<RankedGap>& ranked = scratch_ranked_;
  ranked.clear();
  auto consider = [&](std::int32_t group, std::int32_t index, const Vec2& centre, double r) {
    const double dx = centre.x() - p.x(), dy = centre.y() - p.y();
    const double reach = radius + r, squared = dx * dx + dy * dy;
    if (squared >= reach * reach) return;
    // atan2(0, 0) is 0, so a coincident centre gets bearing 0 and distance 0; the gap cost keeps that finite.
    // Map-scale distances cannot overflow, so the square root of the sum already at hand serves for hypot.
    ranked.push_back({{2.0 * r, std::sqrt(squared), std::atan2(dy, dx)}, group, index});
  };
  const int own = carrying_[robot];
  const bool buckets = own >= 0 && params_.bucket_interaction;
  any_near(robot, [&](std::int32_t j) {
    if (!params_.robot_interaction) return false;
    consider(0, j, row_of(positions_, j), robot_radii_[j]);
    const int b = buckets ? carrying_[j] : -1;
    if (b >= 0) consider(1, b, row_of(bucket_positions_, b), bucket_radii_[b]);
    return false;
  });
  if (buckets) {
    any_listed_bucket(robot, [&](std::int32_t k) {
      consider(1, k, row_of(bucket_positions_, k), bucket_radii_[k]);
      return false;
    });
  }
  // Reference: with no neighbours the heading is kept, walls notwithstanding.
  if (ranked.empty()) return headings_[robot];
  GapObstacle walls[4];
  const std::size_t wall_count = wall_pseudo_obstacles(p, params_.map, params_.best_evade, walls);
  for (std::size_t w = 0; w < wall_count; ++w) ranked.push_back({walls[w], 2, static_cast<std::int32_t>(w)});
  // By bearing, ties by rank: the order a stable sort of robots, buckets and walls (each in index order)
  // gives. A handful of obstacles: insertion sort beats std::sort's set-up and allocates nothing.
  auto before = [](const RankedGap& a, const RankedGap& b) {
    if (a.obstacle.bearing != b.obstacle.bearing) return a.obstacle.bearing < b.obstacle.bearing;
    if (a.group != b.group) return a.group < b.group;
    return a.index < b.index;
  };
  for (std::size_t k = 1; k < ranked.size(); ++k) {
    const RankedGap value = ranked[k];
    std::size_t m = k;
    for (; m > 0 && before(value, ranked[m - 1]); --m) ranked[m] = ranked[m - 1];
    ranked[m] = value;
  }
  std::vector<GapObstacle>& sorted = scratch_gaps_;
  sorted.clear();
  for (const RankedGap& g : ranked) sorted.push_back(g.obstacle);
  return lowest_cost_gap_bisector_sorted(sorted.data(), sorted.size(), headings_[robot]);
}

Obstacle Fleet::cone_obstacle_of(int robot) const {
  check_robot(robot);
  ensure_neighbours();
  ConeSearch search(row_of(positions_, robot), headings_[robot], row_of(heading_dir_, robot),
                    cos_half_angle_, params_.cone);
  const int own = carrying_[robot];
  const bool buckets = own >= 0 && params_.bucket_interaction;
  any_near(
      robot,
      [&](std::int32_t j) {
        if (!params_.robot_interaction) return false;
        search.offer_disc(ObjectKind::kRobot, j, row_of(positions_, j));
        const int b = buckets ? carrying_[j] : -1;
        if (b >= 0) search.offer_disc(ObjectKind::kBucket, b, row_of(bucket_positions_, b));
        return false;
      },
      NeighbourLists::kConeBand);
  if (buckets) {
    any_listed_bucket(robot, [&](std::int32_t k) {
      search.offer_disc(ObjectKind::kBucket, k, row_of(bucket_positions_, k));
      return false;
    });
  }
  if (params_.cone.walls) search.offer_walls(params_.map);
  return search.best();
}

}  // namespace ei
