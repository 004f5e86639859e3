// Discrete state features of a kernel-resident learner (paper section 4.3): the robot's cell on a grid over
// the map, its heading bin, and its task kind. Each is the exact formula of the Python feature of the same
// name (plugins/ei_plugins/state_features), so a state computed here equals the one Python would observe.
#pragma once

#include "geometry.hpp"

#include <cstdint>
#include <vector>

namespace ei {

enum class FeatureKind : std::int8_t {
  kPosition = 0,  ///< cell = row * x_cells + column of a regular grid over a width x height map, clamped
  kHeading = 1,   ///< bin of the heading wrapped to [-pi, pi), bins of 2 pi / bins from -pi
  kTask = 2,      ///< the robot's task state, a small integer the caller sets (Fleet::set_task_state)
};

/// One configured feature; build it with the named constructors, which validate.
struct StateFeature {
  FeatureKind kind = FeatureKind::kTask;
  int x_cells = 1, y_cells = 1;       ///< position only
  double width = 1.0, height = 1.0;   ///< position only: map units
  int bins = 1;                       ///< heading bins, or task values

  static StateFeature position(int x_cells, int y_cells, double width, double height);
  static StateFeature heading(int bins);
  static StateFeature task(int values);

  /// Number of values (0 .. size-1).
  int size() const;
  /// The value for a robot at `centre` with `heading` (radians) and task state `task`. A finite centre
  /// outside the map is clamped to the nearest cell, any finite heading is wrapped, as the Python features
  /// do; a non-finite centre or heading, or a task state outside [0, size), throws std::invalid_argument
  /// (the Python features raise too: they have no cell for NaN).
  int value(const Vec2& centre, double heading, int task) const;
};

/// Mixed-radix combination in configured order (state = state * size + value); 0 without features.
int combined_state(const std::vector<StateFeature>& features, const Vec2& centre, double heading, int task);
/// Product of the sizes (1 without features); throws std::invalid_argument if it does not fit an int.
int state_count(const std::vector<StateFeature>& features);

}  // namespace ei
