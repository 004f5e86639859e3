// Shared geometric vocabulary of the kernel: the map rectangle and disc sets.
#pragma once

#include <Eigen/Core>

#include <cstdint>

namespace ei {

using Vec2 = Eigen::Vector2d;

/// N x 2 row-major matrix of centres; binds to a C-contiguous numpy (N, 2) float64 array without copying.
using Centres = Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor>;
using CentresRef = Eigen::Ref<const Centres>;
using Radii = Eigen::VectorXd;
using RadiiRef = Eigen::Ref<const Radii>;

/// Row i of a centres matrix, and writing one: the two doubles directly. Eigen's row blocks test the data
/// pointer for null each time one is made, a branch in every per-robot loop of the stepper.
inline Vec2 row_of(const Centres& centres, Eigen::Index i) {
  const double* xy = centres.data() + 2 * i;
  return Vec2(xy[0], xy[1]);
}
inline void set_row(Centres& centres, Eigen::Index i, const Vec2& value) {
  double* xy = centres.data() + 2 * i;
  xy[0] = value.x();
  xy[1] = value.y();
}

/// The warehouse floor: the rectangle [0, width] x [0, height] in map units.
struct MapRect {
  double width = 200.0;
  double height = 300.0;
};

/// What a robot can run into; the numeric values are part of the Python API.
enum class ObjectKind : std::int8_t { kNone = 0, kRobot = 1, kBucket = 2, kWall = 3 };

/// Walls are numbered so that events can say which one was hit.
enum class Wall : std::int32_t { kWest = 0, kEast = 1, kSouth = 2, kNorth = 3 };

/// True when the disc (centre, radius) lies wholly inside the map; touching a wall is allowed.
inline bool disc_inside_map(const Vec2& centre, double radius, const MapRect& map) {
  return centre.x() - radius >= 0.0 && centre.x() + radius <= map.width && centre.y() - radius >= 0.0 &&
         centre.y() + radius <= map.height;
}

/// Touching counts as overlap (the reference rejects a move whose discs touch).
inline bool discs_overlap(const Vec2& a, double ra, const Vec2& b, double rb) {
  const double reach = ra + rb;
  return (a - b).squaredNorm() <= reach * reach;
}

}  // namespace ei
