// Conflict detection: the reference's forward-cone rule and a predictive time-to-collision variant.
#pragma once

#include "geometry.hpp"
#include "neighbour_grid.hpp"

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace ei {

/// The reference's forward-cone conflict rule (alphabet-soup reference, section 7 step 3).
struct ConeRule {
  /// Half-angle of the forward cone around the heading, radians (reference: pi/4 + 0.5).
  double half_angle = M_PI / 4.0 + 0.5;
  /// An object whose centre is closer than this is a conflict (reference: 3 robot radii = 12 map units).
  double lookahead = 12.0;
  /// Count walls as obstacles (distance = perpendicular distance of the centre to the wall). Off in the
  /// reference: a station 5 units from the east wall would otherwise be in permanent conflict.
  bool walls = false;
};

/// The obstacle a test found: kind kNone means none.
struct Obstacle {
  ObjectKind kind = ObjectKind::kNone;
  std::int32_t index = -1;
  double distance = std::numeric_limits<double>::infinity();
};

/// Which objects a robot interacts with; mirrors reference section 4 (buckets only while carrying).
struct InteractionMask {
  bool robots = true;
  bool buckets = true;  ///< Still only for a carrying robot.
};

/// A scene of robots and buckets as seen by conflict detection. Views, not owners.
struct Scene {
  CentresRef robot_centres;
  RadiiRef robot_radii;
  CentresRef bucket_centres;
  RadiiRef bucket_radii;
  MapRect map;
};

/// The cone rule applied one object at a time, keeping the nearest (ties: lower kind, then lower index, so
/// the result does not depend on the order objects are offered in). The fleet feeds it from its neighbour
/// lists; nearest_in_cone feeds it from a scan or a grid.
class ConeSearch {
 public:
  ConeSearch(const Vec2& p, double heading, const ConeRule& rule);
  /// The same with the heading's unit vector (cos, sin) and cos(rule.half_angle) already at hand, as the
  /// fleet keeps them: saves the trigonometry of every search that meets an object.
  ConeSearch(const Vec2& p, double heading, const Vec2& direction, double cos_half_angle, const ConeRule& rule);
  /// Inline because it runs for every listed object of every searching robot each step, and most are
  /// rejected by the distance test alone; the rest of the test stays out of line.
  void offer_disc(ObjectKind kind, std::int32_t index, const Vec2& centre) {
    const Vec2 d = centre - p_;
    const double squared = d.squaredNorm();
    if (squared < lookahead_squared_) offer_near_disc(kind, index, d, squared);
  }
  void offer_walls(const MapRect& map);
  const Obstacle& best() const { return best_; }

 private:
  void offer_near_disc(ObjectKind kind, std::int32_t index, const Vec2& d, double squared);
  void offer(const Obstacle& candidate);

  Vec2 p_;
  double heading_;
  ConeRule rule_;
  double lookahead_squared_;
  bool trig_ready_ = false;
  Vec2 direction_ = Vec2::Zero();
  double cos_half_angle_ = 1.0;
  Obstacle best_;
};

/// Bearing of `to - from` measured against `heading`, wrapped to (-pi, pi].
double relative_bearing(const Vec2& from, double heading, const Vec2& to);

/// Nearest object inside robot `robot`'s forward cone whose centre is closer than rule.lookahead.
/// `carried_bucket` is the robot's own bucket (skipped), or -1 when it carries none (then buckets are ignored).
Obstacle nearest_in_cone(const Scene& scene, std::int32_t robot, double heading, std::int32_t carried_bucket,
                         const ConeRule& rule, const InteractionMask& mask);

/// Same test accelerated by grids built over the scene's robots and buckets (either may be null when
/// the corresponding interaction is off). `pad` widens the search to allow for motion since the build.
Obstacle nearest_in_cone(const Scene& scene, const NeighbourGrid* robot_grid, const NeighbourGrid* bucket_grid,
                         double pad, std::int32_t robot, double heading, std::int32_t carried_bucket,
                         const ConeRule& rule, const InteractionMask& mask);

/// Earliest t in [0, horizon] at which two discs moving at constant velocity touch; 0 if they already
/// touch or overlap; +infinity if they do not touch within the horizon.
double time_to_collision(const Vec2& p1, const Vec2& v1, double r1, const Vec2& p2, const Vec2& v2, double r2,
                         double horizon);

/// Earliest t in [0, horizon] at which a disc moving at constant velocity touches a wall; +inf otherwise.
double time_to_wall(const Vec2& p, const Vec2& v, double r, const MapRect& map, double horizon, Wall* which = nullptr);

/// Predictive conflict: the object a robot would touch first, moving at constant velocity within the horizon.
/// `distance` of the result holds the time to collision (seconds).
Obstacle first_predicted_collision(const Scene& scene, const Eigen::Ref<const Centres>& robot_velocities,
                                   std::int32_t robot, std::int32_t carried_bucket, double horizon, bool walls,
                                   const InteractionMask& mask);

}  // namespace ei
