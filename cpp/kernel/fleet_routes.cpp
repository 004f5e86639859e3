// Fleet, part 5: waypoint routes (docs/greedy-world.md sections 3-6) and the parts of the move controller
// that the greedy world's driver rules change: the look-ahead with its horizon, and arrival, which on a route
// goes on from waypoint to waypoint.
#include "fleet.hpp"

#include "require.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace ei {

void Fleet::set_waypoint_graph(WaypointGraph* graph, const CentresRef& positions) {
  for (int i = 0; i < robot_count(); ++i) {
    if (task_kind_[i] == static_cast<std::int8_t>(TaskKind::kRouteTo)) {
      throw std::invalid_argument("set_waypoint_graph: robot " + std::to_string(i) +
                                  " has a route_to command; give it another command first");
    }
  }
  if (graph != nullptr) {
    require(positions.rows() == graph->waypoint_count(),
            "set_waypoint_graph: positions must have one row per waypoint of the graph");
    require(positions.allFinite(), "set_waypoint_graph: positions must be finite");
  }
  for (int i = 0; i < robot_count(); ++i) set_current_waypoint(i, -1);
  graph_ = graph;
  graph_positions_ = graph != nullptr ? Centres(positions) : Centres(0, 2);
}

void Fleet::route_to(int robot, int destination, bool detect_conflicts) {
  check_robot(robot);
  require(graph_ != nullptr, "route_to needs a waypoint graph (set_waypoint_graph)");
  if (destination < 0 || destination >= graph_->waypoint_count()) {
    throw std::invalid_argument("route_to destination " + std::to_string(destination) + " out of range [0, " +
                                std::to_string(graph_->waypoint_count()) + ")");
  }
  task_kind_[robot] = static_cast<std::int8_t>(TaskKind::kRouteTo);
  route_destination_[robot] = destination;
  // The move's own target until its first evaluation: what the evade wait test reads if an evade comes first.
  // The current waypoint stays: a robot standing where its last route ended starts the next one from there.
  goal_.row(robot) = graph_positions_.row(destination);
  detect_conflicts_[static_cast<std::size_t>(robot)] = detect_conflicts;
  frustration_[robot] = 0.0;
  cruise_until_[robot] = time_;
}

// A robot belongs to the robot count of its current waypoint (docs/greedy-world.md section 3).
void Fleet::set_current_waypoint(int robot, int waypoint) {
  const int old = current_waypoint_[robot];
  if (old == waypoint) return;
  if (old >= 0) graph_->remove_robot(old);
  if (waypoint >= 0) graph_->add_robot(waypoint);
  current_waypoint_[robot] = waypoint;
}

Fleet::Outcome Fleet::arrive(int robot) {
  frustration_[robot] = 0.0;
  const bool routing = task_kind_[robot] == static_cast<std::int8_t>(TaskKind::kRouteTo);
  const int destination = routing ? route_destination_[robot] : -1;
  const int current = current_waypoint_[robot];
  if (current == destination) {  // a move to a point has neither
    task_kind_[robot] = static_cast<std::int8_t>(TaskKind::kIdle);
    route_destination_[robot] = -1;
    target_speed_[robot] = 0.0;
    target_changed(robot);
    return raise(robot, EventKind::kArrived, ObjectKind::kNone, -1);
  }
  // At an intermediate waypoint: the next one, searched with the crowding of this moment; the evaluation ends
  // here, so the robot spends at least this step standing at the waypoint. A move to a point that an evade
  // gave a waypoint has no destination to route to: it loses the waypoint and ends where it stands, its
  // target having become that waypoint's position. An unreachable destination also clears the waypoint; the
  // next evaluation snaps to the nearest one and searches again, for ever, as the reference does.
  const int next = destination < 0 ? -1 : graph_->next_waypoint(current, destination, carrying_[robot] >= 0);
  set_current_waypoint(robot, next);  // kNoWaypoint is -1
  return Outcome::kContinue;
}

// Radius max(floor * r, max(speed, target speed) * horizon + 2r), the horizon being the time to the robot's
// next own event, at least horizon_floor. NaN stays NaN (see MoveRules::stale_horizon_quirk).
double Fleet::lookahead_radius(int robot, double speed) {
  const MoveRules& rules = params_.move_rules;
  const double t = time_;
  double horizon = rules.horizon_floor;
  if (rules.stale_horizon_quirk) {
    horizon = std::max(pending_event_minimum(robot) - t, rules.horizon_floor);
  } else {
    double next = std::numeric_limits<double>::infinity();
    if (cruise_until_[robot] > t + kTimeSlack) next = cruise_until_[robot];
    const double accelerating_until = acceleration_end(robot);
    if (accelerating_until > t + kTimeSlack) next = std::min(next, accelerating_until);
    if (next < std::numeric_limits<double>::infinity()) horizon = std::max(next - t, rules.horizon_floor);
  }
  const double radius = robot_radii_[robot];
  const double floor = rules.lookahead_floor_radii * radius;
  const double reach = std::max(speed, target_speed_[robot]) * horizon + 2.0 * radius;
  return reach < floor ? floor : reach;
}

// The reference's robot keeps the earliest of its pending event times (end of a block, of an acceleration, of
// a commitment) and refreshes it only when one is pending; its world asks for it at the start of every step
// and its evade test reads it. The fleet refreshes it at the end of every act and at every collision, which
// sees the same values: nothing a robot has set changes between its act and the next step's start.
double Fleet::pending_event_minimum(int robot) {
  const double t = time_ + kTimeSlack;
  const double cruise = cruise_until_[robot];
  double earliest = std::numeric_limits<double>::infinity();
  bool pending = std::isnan(cruise);  // a NaN time never counts as past in the reference's test
  auto fold = [&](double at) {
    if (at > t) {
      earliest = std::min(earliest, at);
      pending = true;
    }
  };
  fold(frozen_until_[robot]);
  fold(acceleration_end(robot));
  fold(interrupted_acceleration_end_[robot]);
  fold(cruise);
  if (pending) last_min_until_[robot] = earliest;
  return last_min_until_[robot];
}

}  // namespace ei
