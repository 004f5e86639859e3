// Shared pieces of the fleet tests: the reference's step and radius, and fleets of radius-4 discs built
// from point lists.
#pragma once

#include "fleet.hpp"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <vector>

namespace ei::test {

constexpr double kDt = 1.0 / 60.0;
constexpr double kRadius = 4.0;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::uint32_t bit(EventKind k) { return 1u << static_cast<unsigned>(k); }

inline Centres to_centres(const std::vector<Vec2>& points) {
  Centres c(static_cast<Eigen::Index>(points.size()), 2);
  for (std::size_t i = 0; i < points.size(); ++i) c.row(static_cast<Eigen::Index>(i)) = points[i].transpose();
  return c;
}

inline Fleet make_fleet(const FleetParams& params, const std::vector<Vec2>& robots,
                        const std::vector<Vec2>& buckets = {}) {
  const Centres rc = to_centres(robots);
  const Centres bc = to_centres(buckets);
  return Fleet(params, rc, Radii::Constant(rc.rows(), kRadius), bc, Radii::Constant(bc.rows(), kRadius));
}

/// How many events of `kind` (of `robot`, or of any robot when -1) the log holds.
inline int count_events(const std::vector<Event>& log, EventKind kind, int robot = -1) {
  return static_cast<int>(std::count_if(log.begin(), log.end(), [&](const Event& e) {
    return e.kind == kind && (robot < 0 || e.robot == robot);
  }));
}

inline Vec2 pos(const Fleet& f, int i) { return f.positions().row(i).transpose(); }
inline Vec2 vel(const Fleet& f, int i) { return f.velocities().row(i).transpose(); }

}  // namespace ei::test
