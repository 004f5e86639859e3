// The reference's gap-seeking "best evade" direction (alphabet-soup reference, section 8).
#pragma once

#include "geometry.hpp"

#include <cstddef>
#include <vector>

namespace ei {

/// One obstacle as gap seeking sees it.
struct GapObstacle {
  double size;      ///< Angular-weight numerator: a disc's diameter, or a wall's chord.
  double distance;  ///< Centre distance (disc) or perpendicular distance (wall).
  double bearing;   ///< Absolute bearing from the robot, radians.
};

struct BestEvadeOptions {
  /// Neighbours whose discs intersect a circle of this radius are considered (reference: 3 robot radii = 12).
  double radius = 12.0;
  /// Reproduce the reference quirk: the y = 0 wall sits at bearing 3*pi/2 instead of -pi/2, which can yield a
  /// negative gap that then wins. False gives the clean behaviour (bearings all in (-pi, pi]).
  bool south_wall_quirk = true;
  /// Walls within the radius are enough to produce a gap direction: the heading is kept only when nothing at
  /// all is near (the greedy world's driver, docs/greedy-world.md section 6). The reference's simple world
  /// keeps the heading whenever no robot (or, while carrying, bucket) is near, whatever the walls.
  bool walls_alone_make_gap = false;
};

/// Wall pseudo-obstacles for a robot at `p`: every wall closer than options.radius becomes one.
std::vector<GapObstacle> wall_pseudo_obstacles(const Vec2& p, const MapRect& map, const BestEvadeOptions& options);
/// The same written to `out` (room for 4, in the order west, east, south, north); returns how many.
std::size_t wall_pseudo_obstacles(const Vec2& p, const MapRect& map, const BestEvadeOptions& options,
                                  GapObstacle* out);

/// Bisector of the lowest-cost angular gap between obstacles; `current_heading` if there are none.
/// Cost of a gap = mean(size) / (mean(distance) * angular width). Obstacles need not be sorted.
double lowest_cost_gap_bisector(std::vector<GapObstacle> obstacles, double current_heading);

/// The same for obstacles already sorted by bearing (ties in the order the caller wants kept); no copy and
/// no allocation, for the fleet's per-step gap seeking.
double lowest_cost_gap_bisector_sorted(const GapObstacle* sorted, std::size_t count, double current_heading);

/// Best-evade heading for a robot at `p` given the neighbour discs (centres, radii) already selected by the
/// caller (those intersecting the radius-12 circle); walls are added here.
double best_evade_heading(const Vec2& p, double current_heading, const CentresRef& neighbour_centres,
                          const RadiiRef& neighbour_radii, const MapRect& map, const BestEvadeOptions& options);

}  // namespace ei
