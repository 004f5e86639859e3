// Dynamic-window evaluation (Fox, Burgard and Thrun 1997), adapted to the holonomic robots of the warehouse.
#pragma once

#include "geometry.hpp"

#include <functional>

namespace ei {

struct DynamicWindowParams {
  double max_speed = 50.0;   ///< map units per second
  double max_accel = 100.0;  ///< map units per second squared
  /// Reachable set: velocities v with |v - v_now| <= max_accel * window and |v| <= max_speed.
  double window = 0.25;  ///< seconds
  /// Candidates are simulated at constant velocity for this long; a touch within it discards the candidate.
  double horizon = 1.0;  ///< seconds
  int headings = 32;     ///< candidate headings, evenly spaced over the full circle
  int speeds = 5;        ///< candidate speeds, evenly spaced over (0, max_speed]; speed 0 is always a candidate
  double weight_goal = 1.0;       ///< weight of (1 + cos(angle to goal)) / 2
  double weight_clearance = 1.0;  ///< weight of min(clearance, clearance_cap) / clearance_cap
  double weight_speed = 0.5;      ///< weight of speed / max_speed
  double clearance_cap = 24.0;    ///< map units; clearance beyond this earns nothing more
};

/// The most candidates (headings x speeds) one evaluation may have: each costs a pass over every obstacle, so a
/// larger grid would hold the caller for seconds per conflict (the default grid has 160).
constexpr long long kMaxDynamicWindowCandidates = 1LL << 20;

/// @brief Throws std::invalid_argument naming the first parameter out of range: max_speed, horizon and
/// clearance_cap finite and > 0, max_accel and window finite and >= 0, weights finite, headings and speeds
/// >= 1 with at most kMaxDynamicWindowCandidates candidates.
void validate_dynamic_window(const DynamicWindowParams& params);

struct DynamicWindowResult {
  bool found = false;  ///< false when every candidate collides (the robot should stop)
  double heading = 0.0;
  double speed = 0.0;
  double score = 0.0;
  int candidates_kept = 0;  ///< how many candidates survived the collision test
};

/// Obstacles are discs with constant velocities; walls always count. Clearance of a candidate is the smallest
/// surface gap to any obstacle or wall over the horizon (sampled at the candidate's closest approach).
/// `poll`, if given, is called every kDynamicWindowPollCandidates candidates and may throw to abandon the
/// evaluation (the bindings check for Ctrl-C there). Throws std::invalid_argument on invalid params.
DynamicWindowResult evaluate_dynamic_window(const Vec2& position, const Vec2& velocity, double radius, const Vec2& goal,
                                            const CentresRef& obstacle_centres, const CentresRef& obstacle_velocities,
                                            const RadiiRef& obstacle_radii, const MapRect& map,
                                            const DynamicWindowParams& params,
                                            const std::function<void()>& poll = nullptr);
constexpr int kDynamicWindowPollCandidates = 1024;

}  // namespace ei
