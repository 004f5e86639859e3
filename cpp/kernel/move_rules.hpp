// The rules of the move controller that differ between the simple world's robot and the greedy world's
// waypoint driver (docs/greedy-world.md section 5, "What differs from the simple world's move"). One
// controller, Fleet::controller_move_to, runs both; these switches say which. The defaults are the simple
// world's (docs/world.md section 7) and leave it exactly as it was; `driver()` gives the greedy world's.
#pragma once

namespace ei {

struct MoveRules {
  /// Arrival (within tolerance, at rest) is tested before the conflict test and the stuck rule, so a robot at
  /// rest on its target finishes even with something in its cone. The simple world tests it after them.
  bool arrival_first = false;
  /// During a commitment, moving or not, only the evade test (conflict test, stuck rule) runs and the
  /// evaluation ends. The simple world keeps a commitment only while moving with nothing in sight, and with
  /// something in sight runs the whole evaluation.
  bool commitment_evade_test_only = false;
  /// The evade test (conflict test and stuck rule) runs only when something is within the look-ahead, so a
  /// lone robot at rest never counts towards the stuck rule. The simple world counts at every evaluation.
  bool evade_test_needs_sight = false;
  /// The look-ahead radius is at least this many robot radii (simple 3, driver 2.3).
  double lookahead_floor_radii = 3.0;
  /// The look-ahead horizon, time to the robot's next own event, is at least this, s (simple 0.001,
  /// driver 0.05).
  double horizon_floor = 0.001;
  /// With nothing pending the horizon is the one computed last, as the reference's stale minimum event time
  /// is: normally in the past (so the floor), but infinite after a NaN commitment, which with no speed makes
  /// the look-ahead NaN, and a NaN look-ahead sees nothing, not even the robot itself, so the evade test does
  /// not end early and the stuck rule counts (docs/greedy-world.md, "Stuck evades with nothing in sight").
  bool stale_horizon_quirk = false;
  /// The cruise commitment estimate uses the frustrated acceleration a * max(1 - f, 1/128) and, for the
  /// triangular profile, the goal distance shortened by the arrival tolerance.
  bool scaled_cruise_estimate = false;
  /// Evade renews its commitment at every evaluation that drives on, to t_c = (sqrt(2 a r + v^2) - v) / (2 a)
  /// (half the time a robot at speed v accelerating at a takes to cover one radius), and the commitment left
  /// when the evade ends is kept for the move. The simple world's evade commits once, on entry.
  bool evade_renews_commitment = false;
  /// Leaving evade re-snaps the robot's current waypoint to the nearest waypoint of the graph (only with a
  /// graph, and only over a move_to or route_to command).
  bool evade_exit_resnaps = false;

  /// The greedy world's driver (docs/greedy-world.md sections 5-6).
  static MoveRules driver() {
    MoveRules r;
    r.arrival_first = true;
    r.commitment_evade_test_only = true;
    r.evade_test_needs_sight = true;
    r.lookahead_floor_radii = 2.3;
    r.horizon_floor = 0.05;
    r.stale_horizon_quirk = true;
    r.scaled_cruise_estimate = true;
    r.evade_renews_commitment = true;
    r.evade_exit_resnaps = true;
    return r;
  }
};

}  // namespace ei
