// Fleet, part 4: what a robot perceives: legal positions, the evade wait test, the look-ahead, the gap
// seeking of best evade and the conflict cone.
#include "fleet.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace ei {

// ---------------------------------------------------------------- queries


bool Fleet::is_position_free(int robot, const Vec2& p) const {
  auto every = [](const Vec2&) { return true; };
  return position_free_among(robot, p, every, every);
}

// Reference section 9's wait test. The reference asks its quadtree, which from where the robot stands sees
// only the discs filed near it (quadtree_wait_quirk); without the quirk every disc counts.
bool Fleet::evade_goal_free(int robot) const {
  const Vec2 goal = row_of(goal_, robot);
  if (!params_.quadtree_wait_quirk) return is_position_free(robot, goal);
  const Vec2 at = row_of(positions_, robot);
  const double robot_lenience = 4.0 * robot_radii_[robot];
  const int bucket = carrying_[robot];
  const Vec2 bucket_at = bucket >= 0 ? row_of(bucket_positions_, bucket) : at;
  const double bucket_lenience = bucket >= 0 ? 4.0 * bucket_radii_[bucket] : 0.0;
  return position_free_among(
      robot, goal, [&](const Vec2& c) { return robot_tree_.reaches(at, robot_lenience, c); },
      [&](const Vec2& c) { return bucket_tree_.reaches(bucket_at, bucket_lenience, c); });
}

template <class RobotCounts, class BucketCounts>
bool Fleet::position_free_among(int robot, const Vec2& p, RobotCounts&& robot_counts,
                                BucketCounts&& bucket_counts) const {
  check_robot(robot);
  ensure_neighbours();
  const double radius = robot_radii_[robot];
  if (!disc_inside_map(p, radius, params_.map)) return false;
  // `p` may be anywhere, so this asks the grids rather than the robot's list.
  if (params_.robot_interaction && lists_.robot_grid().any_candidate(p, radius + max_robot_radius_ + lists_.pad(), [&](std::int32_t j) {
        return j != robot && discs_overlap(p, radius, row_of(positions_, j), robot_radii_[j]) &&
               robot_counts(row_of(positions_, j));
      })) {
    return false;
  }
  const int bucket = carrying_[robot];
  if (bucket < 0 || !params_.bucket_interaction) return true;
  const Vec2& c = p;  // where its bucket would be
  const double br = bucket_radii_[bucket];
  if (!disc_inside_map(c, br, params_.map)) return false;
  auto touches = [&](std::int32_t k) {
    return discs_overlap(c, br, row_of(bucket_positions_, k), bucket_radii_[k]) &&
           bucket_counts(row_of(bucket_positions_, k));
  };
  if (lists_.any_stored_bucket(c, br + max_bucket_radius_, bucket_carrier_, touches)) return false;
  return !params_.robot_interaction || !lists_.robot_grid().any_candidate(c, br + max_bucket_radius_ + lists_.pad(), [&](std::int32_t j) {
    return j != robot && carrying_[j] >= 0 && touches(carrying_[j]);
  });
}

bool Fleet::anything_visible(int robot, double radius) const {
  const Vec2 p = row_of(positions_, robot);
  const int own = carrying_[robot];
  const bool buckets = own >= 0 && params_.bucket_interaction;
  auto within = [&](const Vec2& c, double r) { return (c - p).squaredNorm() <= (radius + r) * (radius + r); };
  auto robot_seen = [&](std::int32_t j) {
    return params_.robot_interaction && within(row_of(positions_, j), robot_radii_[j]);
  };
  auto carried_seen = [&](std::int32_t j) {
    const int b = buckets && params_.robot_interaction ? carrying_[j] : -1;
    return b >= 0 && within(row_of(bucket_positions_, b), bucket_radii_[b]);
  };
  auto stored_seen = [&](std::int32_t k) { return within(row_of(bucket_positions_, k), bucket_radii_[k]); };
  // The list holds every robot within the lists' core reach, and in a crowd something is nearly always there: look
  // at it first, and beyond it only when the look reaches further.
  if (any_near(robot, [&](std::int32_t j) { return robot_seen(j) || carried_seen(j); })) return true;
  const double widest =
      radius + std::max(max_robot_radius_, buckets ? max_bucket_radius_ : 0.0);
  if (widest > lists_.core_reach()) {
    // A committed cruise can look beyond the lists; then the grid, or a scan of every robot when the
    // look covers more cells than there are robots.
    const double reach = widest + lists_.pad();
    const double cells_per_side = 2.0 * reach / lists_.robot_grid().cell_size() + 1.0;
    auto seen = [&](std::int32_t j) { return j != robot && (robot_seen(j) || carried_seen(j)); };
    if (cells_per_side * cells_per_side > static_cast<double>(robot_count())) {
      for (std::int32_t j = 0; j < robot_count(); ++j)
        if (seen(j)) return true;
    } else if (lists_.robot_grid().any_candidate(p, reach, seen)) {
      return true;
    }
  }
  if (!buckets) return false;
  if (radius + max_bucket_radius_ <= lists_.bucket_reach()) return any_listed_bucket(robot, stored_seen);
  return lists_.any_stored_bucket(p, radius + max_bucket_radius_, bucket_carrier_, stored_seen);
}

double Fleet::best_evade_heading_of(int robot) const {
  check_robot(robot);
  ensure_neighbours();
  const Vec2 p = row_of(positions_, robot);
  const double radius = params_.best_evade.radius;
  std::vector<RankedGap>& ranked = scratch_ranked_;
  ranked.clear();
  auto consider = [&](std::int32_t group, std::int32_t index, const Vec2& centre, double r) {
    const double dx = centre.x() - p.x(), dy = centre.y() - p.y();
    const double reach = radius + r, squared = dx * dx + dy * dy;
    if (squared >= reach * reach) return;
    // atan2(0, 0) is 0, so a coincident centre gets bearing 0 and distance 0; the gap cost keeps that finite.
    // Map-scale distances cannot overflow, so the square root of the sum already at hand serves for hypot.
    ranked.push_back({{2.0 * r, std::sqrt(squared), std::atan2(dy, dx)}, group, index});
  };
  const int own = carrying_[robot];
  const bool buckets = own >= 0 && params_.bucket_interaction;
  any_near(robot, [&](std::int32_t j) {
    if (!params_.robot_interaction) return false;
    consider(0, j, row_of(positions_, j), robot_radii_[j]);
    const int b = buckets ? carrying_[j] : -1;
    if (b >= 0) consider(1, b, row_of(bucket_positions_, b), bucket_radii_[b]);
    return false;
  });
  if (buckets) {
    any_listed_bucket(robot, [&](std::int32_t k) {
      consider(1, k, row_of(bucket_positions_, k), bucket_radii_[k]);
      return false;
    });
  }
  // Reference: with no neighbours the heading is kept, walls notwithstanding (unless walls alone make a gap;
  // with no walls either, the gap search below keeps it).
  if (ranked.empty() && !params_.best_evade.walls_alone_make_gap) return headings_[robot];
  GapObstacle walls[4];
  const std::size_t wall_count = wall_pseudo_obstacles(p, params_.map, params_.best_evade, walls);
  for (std::size_t w = 0; w < wall_count; ++w) ranked.push_back({walls[w], 2, static_cast<std::int32_t>(w)});
  // By bearing, ties by rank: the order a stable sort of robots, buckets and walls (each in index order)
  // gives. A handful of obstacles: insertion sort beats std::sort's set-up and allocates nothing.
  auto before = [](const RankedGap& a, const RankedGap& b) {
    if (a.obstacle.bearing != b.obstacle.bearing) return a.obstacle.bearing < b.obstacle.bearing;
    if (a.group != b.group) return a.group < b.group;
    return a.index < b.index;
  };
  for (std::size_t k = 1; k < ranked.size(); ++k) {
    const RankedGap value = ranked[k];
    std::size_t m = k;
    for (; m > 0 && before(value, ranked[m - 1]); --m) ranked[m] = ranked[m - 1];
    ranked[m] = value;
  }
  std::vector<GapObstacle>& sorted = scratch_gaps_;
  sorted.clear();
  for (const RankedGap& g : ranked) sorted.push_back(g.obstacle);
  return lowest_cost_gap_bisector_sorted(sorted.data(), sorted.size(), headings_[robot]);
}

Obstacle Fleet::cone_obstacle_of(int robot) const {
  check_robot(robot);
  ensure_neighbours();
  ConeSearch search(row_of(positions_, robot), headings_[robot], row_of(heading_dir_, robot),
                    cos_half_angle_, params_.cone);
  const int own = carrying_[robot];
  const bool buckets = own >= 0 && params_.bucket_interaction;
  any_near(
      robot,
      [&](std::int32_t j) {
        if (!params_.robot_interaction) return false;
        search.offer_disc(ObjectKind::kRobot, j, row_of(positions_, j));
        const int b = buckets ? carrying_[j] : -1;
        if (b >= 0) search.offer_disc(ObjectKind::kBucket, b, row_of(bucket_positions_, b));
        return false;
      },
      NeighbourLists::kConeBand);
  if (buckets) {
    any_listed_bucket(robot, [&](std::int32_t k) {
      search.offer_disc(ObjectKind::kBucket, k, row_of(bucket_positions_, k));
      return false;
    });
  }
  if (params_.cone.walls) search.offer_walls(params_.map);
  return search.best();
}

}  // namespace ei
