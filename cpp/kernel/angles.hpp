// Angle helpers shared by the kernel's sources (internal: not part of the Python API).
#pragma once

#include <cmath>

namespace ei {

/// `angle` wrapped to (-pi, pi], radians.
inline double wrap_angle(double angle) {
  // std::remainder lands in [-pi, pi]; the half-open convention matches atan2's range.
  double wrapped = std::remainder(angle, 2.0 * M_PI);
  if (wrapped <= -M_PI) wrapped += 2.0 * M_PI;
  return wrapped;
}

}  // namespace ei
