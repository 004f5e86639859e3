#include "conflicts.hpp"

#include "angles.hpp"

#include <algorithm>
#include <array>

namespace ei {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Total order on obstacles: nearer first, then lower kind, then lower index. Because it is total, the
// brute-force and grid searches agree whatever order they visit objects in.
bool closer(const Obstacle& a, const Obstacle& b) {
  if (a.distance != b.distance) return a.distance < b.distance;
  if (a.kind != b.kind) return a.kind < b.kind;
  return a.index < b.index;
}

// The walls as a robot at `p` sees them: perpendicular distance of the centre (0 once the centre is past
// the wall) and the absolute bearing of the wall's outward normal.
struct WallView {
  Wall wall;
  double distance;
  double bearing;
};

std::array<WallView, 4> walls_seen_from(const Vec2& p, const MapRect& map) {
  return {{{Wall::kWest, std::max(p.x(), 0.0), M_PI},
           {Wall::kEast, std::max(map.width - p.x(), 0.0), 0.0},
           {Wall::kSouth, std::max(p.y(), 0.0), -M_PI / 2.0},
           {Wall::kNorth, std::max(map.height - p.y(), 0.0), M_PI / 2.0}}};
}

Vec2 row(const CentresRef& centres, std::int32_t i) { return Vec2(centres(i, 0), centres(i, 1)); }

bool buckets_count(std::int32_t carried_bucket, const InteractionMask& mask) { return carried_bucket >= 0 && mask.buckets; }

void offer_all(ConeSearch& search, ObjectKind kind, const CentresRef& centres, std::int32_t skip) {
  for (std::int32_t j = 0; j < centres.rows(); ++j)
    if (j != skip) search.offer_disc(kind, j, row(centres, j));
}

}  // namespace

ConeSearch::ConeSearch(const Vec2& p, double heading, const ConeRule& rule)
    : p_(p), heading_(heading), rule_(rule), lookahead_squared_(rule.lookahead * rule.lookahead) {}

ConeSearch::ConeSearch(const Vec2& p, double heading, const Vec2& direction, double cos_half_angle,
                       const ConeRule& rule)
    : p_(p),
      heading_(heading),
      rule_(rule),
      lookahead_squared_(rule.lookahead * rule.lookahead),
      trig_ready_(true),
      direction_(direction),
      cos_half_angle_(cos_half_angle) {}

// Called for every candidate of every moving robot each step, so it avoids sqrt and trigonometry until an
// object is near enough (most searches meet none): |bearing| <= half_angle is d.h >= |d| cos(half_angle).
void ConeSearch::offer_near_disc(ObjectKind kind, std::int32_t index, const Vec2& d, double squared) {
  if (!trig_ready_) {
    direction_ = Vec2(std::cos(heading_), std::sin(heading_));
    cos_half_angle_ = std::cos(rule_.half_angle);
    trig_ready_ = true;
  }
  const double distance = std::sqrt(squared);
  // A coincident centre has bearing atan2(0, 0) = 0, as in the reference: in the cone iff the heading is.
  const double along = distance > 0.0 ? d.dot(direction_) : direction_.x();
  if (along < (distance > 0.0 ? distance : 1.0) * cos_half_angle_) return;
  offer({kind, index, distance});
}

void ConeSearch::offer_walls(const MapRect& map) {
  for (const WallView& w : walls_seen_from(p_, map)) {
    if (!(w.distance < rule_.lookahead)) continue;
    if (std::abs(wrap_angle(w.bearing - heading_)) > rule_.half_angle) continue;
    offer({ObjectKind::kWall, static_cast<std::int32_t>(w.wall), w.distance});
  }
}

void ConeSearch::offer(const Obstacle& candidate) {
  if (closer(candidate, best_)) best_ = candidate;
}

double relative_bearing(const Vec2& from, double heading, const Vec2& to) {
  const Vec2 d = to - from;
  return wrap_angle(std::atan2(d.y(), d.x()) - heading);
}

Obstacle nearest_in_cone(const Scene& scene, std::int32_t robot, double heading, std::int32_t carried_bucket,
                         const ConeRule& rule, const InteractionMask& mask) {
  ConeSearch search(row(scene.robot_centres, robot), heading, rule);
  if (mask.robots) offer_all(search, ObjectKind::kRobot, scene.robot_centres, robot);
  if (buckets_count(carried_bucket, mask)) offer_all(search, ObjectKind::kBucket, scene.bucket_centres, carried_bucket);
  if (rule.walls) search.offer_walls(scene.map);
  return search.best();
}

Obstacle nearest_in_cone(const Scene& scene, const NeighbourGrid* robot_grid, const NeighbourGrid* bucket_grid,
                         double pad, std::int32_t robot, double heading, std::int32_t carried_bucket,
                         const ConeRule& rule, const InteractionMask& mask) {
  const Vec2 p = row(scene.robot_centres, robot);
  ConeSearch search(p, heading, rule);
  // The grids hold centres, and the rule looks at centre distance, so the search reach is the look-ahead
  // plus however far objects may have moved since the grids were built. A missing grid falls back to a scan.
  const double reach = rule.lookahead + std::max(pad, 0.0);
  auto offer_set = [&](const NeighbourGrid* grid, ObjectKind kind, const CentresRef& centres, std::int32_t skip) {
    if (grid == nullptr) {
      offer_all(search, kind, centres, skip);
      return;
    }
    grid->for_each_candidate(p, reach, [&](std::int32_t j) {
      if (j != skip) search.offer_disc(kind, j, row(centres, j));
    });
  };
  if (mask.robots) offer_set(robot_grid, ObjectKind::kRobot, scene.robot_centres, robot);
  if (buckets_count(carried_bucket, mask)) offer_set(bucket_grid, ObjectKind::kBucket, scene.bucket_centres, carried_bucket);
  if (rule.walls) search.offer_walls(scene.map);
  return search.best();
}

double time_to_collision(const Vec2& p1, const Vec2& v1, double r1, const Vec2& p2, const Vec2& v2, double r2,
                         double horizon) {
  const Vec2 dp = p2 - p1, dv = v2 - v1;
  const double reach = r1 + r2;
  const double c = dp.squaredNorm() - reach * reach;
  if (c <= 0.0) return 0.0;  // touching counts as a collision (reference section 4)
  const double a = dv.squaredNorm();
  const double b = 2.0 * dp.dot(dv);
  if (a == 0.0 || b >= 0.0) return kInf;  // no relative motion, or separating
  const double discriminant = b * b - 4.0 * a * c;
  if (discriminant < 0.0) return kInf;  // the closest approach stays outside the reach
  // Smaller root of a t^2 + b t + c = 0 written as 2c / (-b + sqrt(D)): with b < 0 this has no cancellation.
  const double t = 2.0 * c / (-b + std::sqrt(discriminant));
  return t <= horizon ? t : kInf;
}

double time_to_wall(const Vec2& p, const Vec2& v, double r, const MapRect& map, double horizon, Wall* which) {
  // Gap to each wall along its inward normal, and the speed at which that gap closes. Resting against a wall is
  // legal (disc_inside_map), so a touching disc collides only if it moves into the wall; a disc already past a
  // wall collides at once.
  const std::array<std::pair<double, double>, 4> gaps = {{{p.x() - r, -v.x()},
                                                          {map.width - p.x() - r, v.x()},
                                                          {p.y() - r, -v.y()},
                                                          {map.height - p.y() - r, v.y()}}};
  double best = kInf;
  for (int w = 0; w < 4; ++w) {
    const auto [gap, closing] = gaps[w];
    double t = kInf;
    if (gap < 0.0)
      t = 0.0;
    else if (closing > 0.0)
      t = gap / closing;
    if (t <= horizon && t < best) {
      best = t;
      if (which != nullptr) *which = static_cast<Wall>(w);
    }
  }
  return best;
}

Obstacle first_predicted_collision(const Scene& scene, const Eigen::Ref<const Centres>& robot_velocities,
                                   std::int32_t robot, std::int32_t carried_bucket, double horizon, bool walls,
                                   const InteractionMask& mask) {
  const Vec2 p = row(scene.robot_centres, robot);
  const Vec2 v = row(robot_velocities, robot);
  const double r = scene.robot_radii[robot];
  Obstacle best;
  auto offer = [&](ObjectKind kind, std::int32_t index, double t) {
    const Obstacle candidate{kind, index, t};
    if (t <= horizon && closer(candidate, best)) best = candidate;
  };
  if (mask.robots) {
    for (std::int32_t j = 0; j < scene.robot_centres.rows(); ++j)
      if (j != robot)
        offer(ObjectKind::kRobot, j,
              time_to_collision(p, v, r, row(scene.robot_centres, j), row(robot_velocities, j), scene.robot_radii[j],
                                horizon));
  }
  if (buckets_count(carried_bucket, mask)) {
    // The carried bucket moves with the robot and meets the other buckets with its own disc (reference
    // section 4). The scene does not say who carries the others, so they are taken as standing still.
    const Vec2 own = row(scene.bucket_centres, carried_bucket);
    const double own_radius = scene.bucket_radii[carried_bucket];
    for (std::int32_t j = 0; j < scene.bucket_centres.rows(); ++j)
      if (j != carried_bucket)
        offer(ObjectKind::kBucket, j,
              time_to_collision(own, v, own_radius, row(scene.bucket_centres, j), Vec2::Zero(), scene.bucket_radii[j],
                                horizon));
  }
  if (walls) {
    Wall which = Wall::kWest;
    const double t = time_to_wall(p, v, r, scene.map, horizon, &which);
    offer(ObjectKind::kWall, static_cast<std::int32_t>(which), t);
  }
  return best;
}

}  // namespace ei
