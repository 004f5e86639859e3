// Fleet, part 2: the controllers a robot runs when it acts (reference sections 7 and 9) and the
// decisions they raise: events, reflexes and the kernel learner.
#include "fleet.hpp"

#include "angles.hpp"

#include <algorithm>
#include <cmath>

namespace ei {

Fleet::Outcome Fleet::raise(int robot, EventKind kind, ObjectKind other_kind, std::int32_t other) {
  const Event event{time_, robot, kind, other_kind, other};
  log_event(event);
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
      target_changed(robot);
      return Outcome::kContinue;
    case ManoeuvreKind::kHold:
      if (time_ >= man_end_[robot] - kTimeSlack) return finish_manoeuvre(robot);
      target_speed_[robot] = 0.0;
      target_changed(robot);
      return Outcome::kContinue;
    case ManoeuvreKind::kProceed:
      if (time_ >= man_end_[robot] - kTimeSlack) return finish_manoeuvre(robot);
      return run_task(robot, /*suppress_conflicts=*/true);
    case ManoeuvreKind::kNone:
      break;
  }
  return run_task(robot, false);
}

Fleet::Outcome Fleet::finish_manoeuvre(int robot, bool keep_commitment) {
  manoeuvre_kind_[robot] = static_cast<std::int8_t>(ManoeuvreKind::kNone);
  const double committed_until = cruise_until_[robot];
  clear_manoeuvre_state(robot);
  if (keep_commitment) cruise_until_[robot] = committed_until;
  if (raise(robot, EventKind::kManoeuvreDone, ObjectKind::kNone, -1) == Outcome::kStop) return Outcome::kStop;
  // The reference pops the evade state and lets the interrupted move act in the same step.
  return run_task(robot, false);
}

Fleet::Outcome Fleet::run_task(int robot, bool suppress_conflicts) {
  switch (static_cast<TaskKind>(task_kind_[robot])) {
    case TaskKind::kMoveTo:
    case TaskKind::kRouteTo:
      return controller_move_to(robot, suppress_conflicts);
    case TaskKind::kDrive:
      if (time_ >= task_end_[robot] - kTimeSlack) {
        task_kind_[robot] = static_cast<std::int8_t>(TaskKind::kIdle);
        target_speed_[robot] = 0.0;
        target_changed(robot);
        return raise(robot, EventKind::kCommandDone, ObjectKind::kNone, -1);
      }
      point(robot, task_heading_[robot]);
      target_speed_[robot] = task_speed_[robot];
      target_changed(robot);
      return Outcome::kContinue;
    case TaskKind::kHold:
      target_speed_[robot] = 0.0;
      target_changed(robot);
      if (time_ >= task_end_[robot] - kTimeSlack) {
        task_kind_[robot] = static_cast<std::int8_t>(TaskKind::kIdle);
        return raise(robot, EventKind::kCommandDone, ObjectKind::kNone, -1);
      }
      return Outcome::kContinue;
    case TaskKind::kIdle:
      target_speed_[robot] = 0.0;
      target_changed(robot);
      return Outcome::kContinue;
  }
  return Outcome::kContinue;
}

// Reference section 7, evaluated every unblocked step; with the driver's rules (MoveRules), the greedy
// world's move of docs/greedy-world.md section 5, whose steps are named "driver n" below.
Fleet::Outcome Fleet::controller_move_to(int robot, bool suppress_conflicts) {
  const MoveRules& rules = params_.move_rules;
  const double t = time_;
  const Vec2 p = row_of(positions_, robot);
  const Vec2 velocity = row_of(velocities_, robot);
  // With single precision, speeds and distances are measured as the reference measures them.
  const double speed = single_precision_ ? single_precision::length(velocity) : velocity.norm();
  const double radius = robot_radii_[robot];
  const double a = params_.max_accel;

  const bool committed = cruise_until_[robot] > t + kTimeSlack;
  if (rules.commitment_evade_test_only) {
    // Driver 1: during a commitment, moving or not, only the evade test runs.
    if (committed) {
      Outcome outcome = Outcome::kContinue;
      evade_test(robot, speed, suppress_conflicts, outcome);
      return outcome;
    }
  } else if (speed > 0.0 && committed) {
    // 1-2: a moving robot keeps its commitment while nothing is in sight of where it can be by its next event.
    if (!anything_visible(robot, lookahead_radius(robot, speed))) return Outcome::kContinue;
  }

  // Driver 2-3: a route drives to the robot's current waypoint, snapped to the nearest one when missing. The
  // target stays that waypoint's position after the waypoint is cleared (the evade wait test reads it).
  if (graph_ != nullptr) {
    if (current_waypoint_[robot] < 0 && task_kind_[robot] == static_cast<std::int8_t>(TaskKind::kRouteTo))
      set_current_waypoint(robot, graph_->nearest(p.x(), p.y()));
    const int current = current_waypoint_[robot];
    if (current >= 0) goal_.row(robot) = graph_positions_.row(current);
  }
  const Vec2 goal = row_of(goal_, robot);
  const Vec2 to_goal = goal - p;
  const double distance = single_precision_ ? single_precision::length(Vec2(single_precision::rounded(goal.x()) -
                                                                                single_precision::rounded(p.x()),
                                                                            single_precision::rounded(goal.y()) -
                                                                                single_precision::rounded(p.y())))
                                            : to_goal.norm();
  const bool at_goal = distance < params_.arrival_tolerance && speed == 0.0;

  // Driver 4: arrival first.
  if (rules.arrival_first && at_goal) return arrive(robot);
  // 3-4 (driver 5): conflict test and stuck rule.
  Outcome outcome = Outcome::kContinue;
  if (evade_test(robot, speed, suppress_conflicts, outcome)) return outcome;
  // 5: arrival.
  if (at_goal) return arrive(robot);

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
    target_changed(robot);
    cruise_until_[robot] = acceleration_end(robot);
    return Outcome::kContinue;
  }

  // 7: braking, committed until at rest. Every evaluation that brakes again (one with something in sight
  // during the commitment) halves frustration's distance to 1, so a robot in a crowd creeps in slowly.
  if (speed > 0.0 && speed * speed / (2.0 * a) > distance) {
    target_speed_[robot] = 0.0;
    target_changed(robot);
    cruise_until_[robot] = acceleration_end(robot);
    frustration_[robot] = (frustration_[robot] + 1.0) / 2.0;
    return Outcome::kContinue;
  }

  // 8: cruise towards the goal. The robot commits to the end of its acceleration if accelerating and then
  // braking fit into the distance left (at full speed both are 0: no commitment, braking is checked every
  // evaluation); otherwise to the switching time of a triangular speed profile along the heading's dominant
  // axis, which the reference's formula puts in the past (no commitment) when that component is negative.
  // The driver estimates both with the frustrated acceleration (the body still accelerates at a), and the
  // profile with the goal shortened by the tolerance, which within the tolerance takes the square root of a
  // negative number: the commitment is NaN, which never holds (and see MoveRules::stale_horizon_quirk).
  const double factor = std::max(1.0 - frustration_[robot], 1.0 / 128.0);
  const double cruise = params_.max_speed * factor;
  target_speed_[robot] = cruise;
  target_changed(robot);
  const double estimate_accel = rules.scaled_cruise_estimate ? a * factor : a;
  const double accel_end_time = acceleration_end(robot) - t;
  const double accel_time = rules.scaled_cruise_estimate ? accel_end_time / factor : accel_end_time;
  const double accel_distance = speed * accel_time + 0.5 * estimate_accel * accel_time * accel_time;
  // The reference estimates the braking distance with the acceleration time (quirk); the clean estimate
  // uses the braking time cruise / a. Both agree when starting from rest.
  const double decel_time = params_.cruise_estimate_quirk ? accel_time : cruise / estimate_accel;
  const double brake_distance = 0.5 * estimate_accel * decel_time * decel_time;
  if (accel_distance + brake_distance <= distance) {
    cruise_until_[robot] = t + accel_end_time;
  } else {
    const Vec2 dir = single_precision_ ? row_of(single_dir_, robot) : heading_vec;
    const bool along_x = std::abs(dir.x()) > std::abs(dir.y());
    const double component = along_x ? dir.x() : dir.y();
    const double axis_speed = along_x ? velocity.x() : velocity.y();
    const double axis_accel = estimate_accel * component;
    const double goal_left = rules.scaled_cruise_estimate ? distance - params_.arrival_tolerance : distance;
    const double root = std::sqrt(2.0 * axis_accel * goal_left * component + axis_speed * axis_speed);
    cruise_until_[robot] = t + M_SQRT2 * (root - M_SQRT2 * axis_speed) / (2.0 * axis_accel);
  }
  return Outcome::kContinue;
}

// The conflict test and the stuck rule (reference section 7 steps 3-4; the driver's evade test, greedy-world
// section 5 step 5, runs them only with something within the look-ahead).
bool Fleet::evade_test(int robot, double speed, bool suppress_conflicts, Outcome& outcome) {
  bool blind = false;  // a NaN look-ahead: the reference finds nothing at all, so no conflict either
  if (params_.move_rules.evade_test_needs_sight) {
    const double look = lookahead_radius(robot, speed);
    if (std::isnan(look)) {
      blind = true;
    } else if (!anything_visible(robot, look)) {
      return false;
    }
  }

  // 3: conflict test.
  if (!blind && detect_conflicts_[static_cast<std::size_t>(robot)] && !suppress_conflicts) {
    const Obstacle obstacle = cone_obstacle_of(robot);
    if (obstacle.kind != ObjectKind::kNone) {
      frustration_[robot] = 0.0;
      outcome = decide(robot, EventKind::kConflict, obstacle);
      return true;
    }
  }

  // 4: stuck rule. The count is the robot's: it outlives moves and evades, and firing does not reset it, so
  // a robot that still cannot move is stuck again at its next evaluation.
  int& stuck = stuck_count_[static_cast<std::size_t>(robot)];
  if (speed > 0.0) {
    stuck = 0;
  } else if (++stuck > params_.stuck_evaluations) {
    frustration_[robot] = 0.0;
    outcome = decide(robot, EventKind::kBlocked, Obstacle{});
    return true;
  }
  return false;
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
  const Reflex& reflex = reflexes_[static_cast<std::size_t>(robot)][trigger == EventKind::kConflict ? 0 : 1];
  if (reflex.kind == ReflexKind::kAsk) return raise(robot, trigger, obstacle.kind, obstacle.index);
  log_event(Event{time_, robot, trigger, obstacle.kind, obstacle.index});
  apply_reflex(robot, reflex, obstacle);
  return Outcome::kContinue;
}

// Exactly the Coordinator's decision in Python, in its order: the EI of the previous choice from this robot's
// intervals (from its previous conflict to its latest resume, and from then to now), the update, the choice
// (the learner's own random stream), then the chosen method's answer (the fleet's stream, as respond() uses).
void Fleet::decide_by_learner(int robot, EventKind trigger, const Obstacle& obstacle) {
  KernelLearner& k = *learner_;
  const double previous = books_.last_decision_time()[robot];
  const double resumed = books_.last_resume_time()[robot];
  const int state = combined_state(k.features, row_of(positions_, robot), headings_[robot],
                                   task_state_[static_cast<std::size_t>(robot)]);
  const int action = k.table.decide(robot, state, resumed - previous, time_ - resumed);
  log_event(Event{time_, robot, trigger, obstacle.kind, obstacle.index, static_cast<std::int16_t>(action)});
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

// Reference section 9, evaluated every unblocked step; with the driver's rules, greedy-world section 6.
Fleet::Outcome Fleet::controller_evade(int robot) {
  if (time_ < cruise_until_[robot] - kTimeSlack) return Outcome::kContinue;
  const MoveRules& rules = params_.move_rules;
  const auto task = static_cast<TaskKind>(task_kind_[robot]);
  const bool moving_to = task == TaskKind::kMoveTo || task == TaskKind::kRouteTo;
  const bool target_free = !moving_to || evade_goal_free(robot);
  if (!target_free && random_.bernoulli(wait_probability_)) return Outcome::kContinue;
  target_speed_[robot] = params_.max_speed;
  target_changed(robot);
  if (rules.evade_renews_commitment) {
    const double a = params_.max_accel, v = params_.max_speed;
    cruise_until_[robot] = time_ + (std::sqrt(2.0 * a * robot_radii_[robot] + v * v) - v) / (2.0 * a);
  }
  point(robot, best_evade_heading_of(robot));
  if (random_.bernoulli(exit_probability_)) {
    // The driver takes up the route from the waypoint nearest to where the evade has left it, which may lie
    // behind it or across a one-way edge, and gives a move to a point a waypoint too (section 6).
    if (rules.evade_exit_resnaps && graph_ != nullptr && moving_to) {
      const Vec2 p = row_of(positions_, robot);
      set_current_waypoint(robot, graph_->nearest(p.x(), p.y()));
    }
    return finish_manoeuvre(robot, rules.evade_renews_commitment);
  }
  return Outcome::kContinue;
}

}  // namespace ei
