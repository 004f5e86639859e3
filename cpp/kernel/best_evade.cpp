#include "best_evade.hpp"

#include "angles.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace ei {
namespace {

// Cost of the gap between two obstacles `width` radians apart (reference section 8). The reference divides
// without guards; here a zero denominator (coincident centre, or two obstacles at one bearing) makes the gap
// unusable rather than NaN, and a negative width (the south-wall quirk) keeps its negative, winning cost.
double gap_cost(const GapObstacle& a, const GapObstacle& b, double width) {
  const double size = 0.5 * (a.size + b.size);
  const double denominator = 0.5 * (a.distance + b.distance) * width;
  if (denominator == 0.0 || !std::isfinite(denominator)) return std::numeric_limits<double>::infinity();
  return size / denominator;
}

}  // namespace

std::size_t wall_pseudo_obstacles(const Vec2& p, const MapRect& map, const BestEvadeOptions& options,
                                  GapObstacle* out) {
  const double radius = options.radius;
  const double south = options.south_wall_quirk ? 1.5 * M_PI : -0.5 * M_PI;
  // Order west, east, south, north: the order is kept by the stable sort when two bearings tie.
  const GapObstacle walls[4] = {{0.0, p.x(), M_PI},
                                {0.0, map.width - p.x(), 0.0},
                                {0.0, p.y(), south},
                                {0.0, map.height - p.y(), 0.5 * M_PI}};
  std::size_t count = 0;
  for (GapObstacle wall : walls) {
    if (!(wall.distance < radius)) continue;
    // A centre past the wall is treated as on it, so the chord is at most the diameter and never NaN.
    wall.distance = std::max(wall.distance, 0.0);
    wall.size = 2.0 * std::sqrt(radius * radius - wall.distance * wall.distance);
    out[count++] = wall;
  }
  return count;
}

std::vector<GapObstacle> wall_pseudo_obstacles(const Vec2& p, const MapRect& map, const BestEvadeOptions& options) {
  GapObstacle walls[4];
  const std::size_t count = wall_pseudo_obstacles(p, map, options, walls);
  return std::vector<GapObstacle>(walls, walls + count);
}

double lowest_cost_gap_bisector(std::vector<GapObstacle> obstacles, double current_heading) {
  std::stable_sort(obstacles.begin(), obstacles.end(),
                   [](const GapObstacle& a, const GapObstacle& b) { return a.bearing < b.bearing; });
  return lowest_cost_gap_bisector_sorted(obstacles.data(), obstacles.size(), current_heading);
}

double lowest_cost_gap_bisector_sorted(const GapObstacle* sorted, std::size_t count, double current_heading) {
  if (count == 0) return current_heading;
  // Closing the circle: the gap after the last obstacle ends at the first one, one turn later.
  auto at = [&](std::size_t k) {
    if (k < count) return sorted[k];
    GapObstacle wrap = sorted[0];
    wrap.bearing += 2.0 * M_PI;
    return wrap;
  };
  double best_cost = std::numeric_limits<double>::infinity();
  std::size_t best = 0;
  for (std::size_t k = 0; k < count; ++k) {
    const GapObstacle a = sorted[k], b = at(k + 1);
    const double cost = gap_cost(a, b, b.bearing - a.bearing);
    if (cost < best_cost) {  // strict: the first of equal gaps wins
      best_cost = cost;
      best = k;
    }
  }
  return wrap_angle(0.5 * (sorted[best].bearing + at(best + 1).bearing));
}

double best_evade_heading(const Vec2& p, double current_heading, const CentresRef& neighbour_centres,
                          const RadiiRef& neighbour_radii, const MapRect& map, const BestEvadeOptions& options) {
  // Reference: with no neighbours the heading is kept, walls notwithstanding (unless walls alone make a gap).
  if (neighbour_centres.rows() == 0 && !options.walls_alone_make_gap) return current_heading;
  std::vector<GapObstacle> obstacles;
  obstacles.reserve(neighbour_centres.rows() + 4);
  for (Eigen::Index j = 0; j < neighbour_centres.rows(); ++j) {
    const double dx = neighbour_centres(j, 0) - p.x(), dy = neighbour_centres(j, 1) - p.y();
    // atan2(0, 0) is 0, so a coincident centre gets bearing 0 and distance 0; gap_cost keeps that finite.
    obstacles.push_back({2.0 * neighbour_radii[j], std::sqrt(dx * dx + dy * dy), std::atan2(dy, dx)});
  }
  for (const GapObstacle& wall : wall_pseudo_obstacles(p, map, options)) obstacles.push_back(wall);
  return lowest_cost_gap_bisector(std::move(obstacles), current_heading);
}

}  // namespace ei
