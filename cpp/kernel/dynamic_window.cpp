#include "dynamic_window.hpp"

#include "angles.hpp"
#include "conflicts.hpp"
#include "require.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace ei {
namespace {

// Smallest surface gap between two constant-velocity discs over [0, horizon]: the centre distance is convex in
// t, so its minimum is at the closest-approach time clamped to the interval.
double min_gap(const Vec2& p1, const Vec2& v1, double r1, const Vec2& p2, const Vec2& v2, double r2, double horizon) {
  const Vec2 dp = p2 - p1, dv = v2 - v1;
  const double speed2 = dv.squaredNorm();
  const double t = speed2 > 0.0 ? std::clamp(-dp.dot(dv) / speed2, 0.0, horizon) : 0.0;
  return (dp + dv * t).norm() - r1 - r2;
}

// Smallest gap to the walls over [0, horizon]; each gap is linear in t, so the ends of the interval suffice.
double min_wall_gap(const Vec2& p, const Vec2& v, double r, const MapRect& map, double horizon) {
  const Vec2 end = p + v * horizon;
  const double x_low = std::min(p.x(), end.x()), x_high = std::max(p.x(), end.x());
  const double y_low = std::min(p.y(), end.y()), y_high = std::max(p.y(), end.y());
  return std::min({x_low, map.width - x_high, y_low, map.height - y_high}) - r;
}

}  // namespace

void validate_dynamic_window(const DynamicWindowParams& p) {
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  auto non_negative = [](double v) { return std::isfinite(v) && v >= 0.0; };
  require(positive(p.max_speed), "max_speed must be finite and > 0");
  // No acceleration (or no window) leaves standing still as the one reachable velocity: legal, if dull.
  require(non_negative(p.max_accel), "max_accel must be finite and >= 0");
  require(non_negative(p.window), "window must be finite and >= 0");
  require(positive(p.horizon), "horizon must be finite and > 0");
  require(positive(p.clearance_cap), "clearance_cap must be finite and > 0");
  require(std::isfinite(p.weight_goal), "weight_goal must be finite");
  require(std::isfinite(p.weight_clearance), "weight_clearance must be finite");
  require(std::isfinite(p.weight_speed), "weight_speed must be finite");
  require(p.headings >= 1, "headings must be >= 1");
  require(p.speeds >= 1, "speeds must be >= 1");
  const long long candidates = static_cast<long long>(p.headings) * p.speeds;
  require(candidates <= kMaxDynamicWindowCandidates,
          "headings x speeds must be at most " + std::to_string(kMaxDynamicWindowCandidates) + " candidates, got " +
              std::to_string(p.headings) + " x " + std::to_string(p.speeds) + " = " + std::to_string(candidates));
}

DynamicWindowResult evaluate_dynamic_window(const Vec2& position, const Vec2& velocity, double radius, const Vec2& goal,
                                            const CentresRef& obstacle_centres, const CentresRef& obstacle_velocities,
                                            const RadiiRef& obstacle_radii, const MapRect& map,
                                            const DynamicWindowParams& params,
                                            const std::function<void()>& poll) {
  validate_dynamic_window(params);
  const Eigen::Index obstacles = obstacle_centres.rows();
  if (obstacle_velocities.rows() != obstacles || obstacle_radii.size() != obstacles)
    throw std::invalid_argument("evaluate_dynamic_window: obstacle arrays differ in length");

  // The reachable set is a disc around the current velocity; a small tolerance keeps candidates that sit exactly
  // on its rim (such as the current velocity's own speed step) from being lost to rounding.
  const double reach = params.max_accel * params.window;
  const double reach_tolerance = 1e-9 * (1.0 + reach);
  const Vec2 to_goal = goal - position;
  const double goal_distance = to_goal.norm();
  const double goal_bearing = std::atan2(to_goal.y(), to_goal.x());

  DynamicWindowResult result;
  int until_poll = kDynamicWindowPollCandidates;
  auto consider = [&](double heading, double speed) {
    if (poll && --until_poll == 0) {
      until_poll = kDynamicWindowPollCandidates;
      poll();
    }
    const Vec2 v = speed * Vec2(std::cos(heading), std::sin(heading));
    if ((v - velocity).norm() > reach + reach_tolerance || speed > params.max_speed) return;
    if (std::isfinite(time_to_wall(position, v, radius, map, params.horizon))) return;
    double clearance = min_wall_gap(position, v, radius, map, params.horizon);
    for (Eigen::Index j = 0; j < obstacles; ++j) {
      const Vec2 c(obstacle_centres(j, 0), obstacle_centres(j, 1));
      const Vec2 w(obstacle_velocities(j, 0), obstacle_velocities(j, 1));
      if (std::isfinite(time_to_collision(position, v, radius, c, w, obstacle_radii[j], params.horizon))) return;
      clearance = std::min(clearance, min_gap(position, v, radius, c, w, obstacle_radii[j], params.horizon));
    }
    ++result.candidates_kept;

    // Standing still neither approaches nor leaves the goal, and a robot already at its goal has no preferred
    // heading: both score the neutral 1/2.
    const double goal_term = (speed > 0.0 && goal_distance > 0.0) ? 0.5 * (1.0 + std::cos(heading - goal_bearing)) : 0.5;
    const double clearance_term = std::clamp(clearance, 0.0, params.clearance_cap) / params.clearance_cap;
    const double speed_term = params.max_speed > 0.0 ? speed / params.max_speed : 0.0;
    const double score =
        params.weight_goal * goal_term + params.weight_clearance * clearance_term + params.weight_speed * speed_term;
    if (!result.found || score > result.score) {  // strict: the first best in candidate order wins
      result.found = true;
      result.heading = wrap_angle(heading);
      result.speed = speed;
      result.score = score;
    }
  };

  // Candidate order is part of the contract (it breaks ties): rest first, then each heading from 0 upwards with
  // its speeds ascending. At rest the robot is taken to face the goal, as the reference turns before it goes.
  consider(goal_distance > 0.0 ? goal_bearing : 0.0, 0.0);
  for (int h = 0; h < params.headings; ++h) {
    const double heading = 2.0 * M_PI * h / params.headings;
    for (int s = 1; s <= params.speeds; ++s) consider(heading, params.max_speed * s / params.speeds);
  }
  return result;
}

}  // namespace ei
