// The reference's single-precision velocity arithmetic (alphabet-soup reference, section 4), used with
// reference steps when FleetParams::float_velocity_quirk is set.
//
// The reference stores headings, target velocities and velocities as 32-bit floats, while its clock and
// step lengths are doubles. Each step it sets the velocity to the target, rescales it in single precision
// if it exceeds the speed limit, and limits the change by the acceleration: the change rate, rounded to
// single precision, is tested against the limit in double precision, and when over it the velocity becomes
// the old one plus the limit's share along the change, rounded back to single precision. Because the
// rounded change rate of the last braking step can exceed the limit by rounding alone, braking can end a
// hair short of zero (around 1e-13 to 1e-6 map units/s): the robot is then not at rest, which arrival,
// pickup and the stuck count all test exactly.
//
// Every value these functions return is a double holding a float exactly, so that the rest of the kernel
// keeps its double arrays. The arithmetic below must be evaluated as written (no fused multiply-add; the
// kernel is compiled with -ffp-contract=off).
#pragma once

#include "geometry.hpp"

#include <cmath>

namespace ei {
namespace single_precision {

/// Rounds to single precision. The empty asm makes the rounded value opaque to the optimiser: GCC 12's
/// basic-block vectoriser was seen (at -O2, in Fleet::integrate) to drop a double-to-float-to-double round
/// trip altogether, which silently undid the reference's arithmetic.
inline float rounded(double value) {
  float f = static_cast<float>(value);
#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
  asm("" : "+x"(f));
#elif defined(__GNUC__) && defined(__aarch64__)
  asm("" : "+w"(f));
#elif defined(__GNUC__)
  asm("" : "+m"(f));
#endif
  return f;
}

/// A heading as the reference stores it: rounded to single precision, then wrapped into [0, 2 pi) in
/// double precision and rounded again.
inline float heading(double radians) {
  constexpr double kTurn = 2.0 * M_PI;
  float h = rounded(radians);
  const double d = h;
  if (d >= kTurn) {
    h = rounded(d - kTurn * std::floor(d / kTurn));
  } else if (d < 0.0) {
    h = rounded(d + kTurn * std::ceil(-d / kTurn));
  }
  return h;
}

/// (cos, sin) of the stored heading, in double precision: what a target velocity is made of.
inline Vec2 direction(double radians) {
  const double h = heading(radians);
  return Vec2(std::cos(h), std::sin(h));
}

/// The target velocity the reference holds for `speed` along `dir` (from direction()): each component is
/// the product of the single-precision speed and the double-precision cosine or sine, rounded.
inline Vec2 target(double speed, const Vec2& dir) {
  const double s = rounded(speed);
  return Vec2(rounded(s * dir.x()), rounded(s * dir.y()));
}

/// The velocity a step starts from when its target is `target` (from target()): the target itself, or,
/// when its single-precision squared norm exceeds the limit's, the target rescaled onto the limit
/// component by component in single precision.
inline Vec2 speed_limited(const Vec2& target, double max_speed) {
  const float x = rounded(target.x()), y = rounded(target.y());
  const float limit = rounded(max_speed);
  const float squared = x * x + y * y;
  if (!(squared > limit * limit)) return target;
  const float norm = rounded(std::sqrt(static_cast<double>(squared)));
  return Vec2(limit * (x / norm), limit * (y / norm));
}

/// The velocity after a step of `dt` seconds from `old` towards `wanted` (from speed_limited()), the change
/// limited by `max_accel`.
inline Vec2 accelerated(const Vec2& old, const Vec2& wanted, double dt, double max_accel) {
  const float ox = rounded(old.x()), oy = rounded(old.y());
  const float wx = rounded(wanted.x()), wy = rounded(wanted.y());
  // Cruising at the target: a zero change has rate 0, within any limit (and spares two divisions).
  if (wx == ox && wy == oy) return Vec2(wx, wy);
  // The change is a float difference; its rate over the double step is rounded to float.
  const double rate_x = rounded(rounded(wx - ox) / dt);
  const double rate_y = rounded(rounded(wy - oy) / dt);
  const float limit = rounded(max_accel);
  const double limit_squared = limit * limit;  // a float product, widened
  if (!(rate_x * rate_x + rate_y * rate_y > limit_squared)) return Vec2(wx, wy);
  const double rate = std::sqrt(rate_x * rate_x + rate_y * rate_y);
  const double reach = static_cast<double>(limit) * dt;
  return Vec2(rounded(ox + reach * (rate_x / rate)), rounded(oy + reach * (rate_y / rate)));
}

/// Seconds until `velocity` reaches the unlimited `target` (from target()) at `max_accel`, in single precision:
/// the reference fixes its acceleration event at this much after each change of target. Along headings whose
/// rounded full-speed target exceeds the speed limit, the limited velocity never equals the target, so this
/// stays a hair above 0 at full speed and holds every step at its minimum.
inline double acceleration_time(const Vec2& target, const Vec2& velocity, double max_accel) {
  const float dx = rounded(target.x()) - rounded(velocity.x());
  const float dy = rounded(target.y()) - rounded(velocity.y());
  const float gap = rounded(std::sqrt(static_cast<double>(dx * dx + dy * dy)));
  return gap / rounded(max_accel);
}

/// The position after a step of `dt` seconds at `velocity`: the reference stores positions in single
/// precision too, so a velocity of a few 1e-7 no longer moves a robot.
inline Vec2 moved(const Vec2& position, const Vec2& velocity, double dt) {
  return Vec2(rounded(velocity.x() * dt + position.x()), rounded(velocity.y() * dt + position.y()));
}

/// A length as the reference measures distances and speeds: single-precision components, sum and root.
inline double length(const Vec2& v) {
  const float x = rounded(v.x()), y = rounded(v.y());
  return rounded(std::sqrt(static_cast<double>(x * x + y * y)));
}

}  // namespace single_precision
}  // namespace ei
