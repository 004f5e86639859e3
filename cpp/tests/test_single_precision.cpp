// The reference's single-precision velocity arithmetic (single_precision.hpp) on values measured in the Java
// reference's lone 30-unit leg (velocities and step ends as it printed them).
#include "single_precision.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace ei {
namespace {

namespace sp = single_precision;

TEST(SinglePrecision, ALastBrakingStepOverTheLimitByRoundingStopsShortOfRest) {
  // Java: 6.800003 at 1.0759999752044678 s, braking to 0 until its event at 1.1439999938011169 s; the
  // rounded rate 100.00002 exceeds the limit, so the velocity becomes 6.800003 - 100 dt, rounded: 1.1920929e-6.
  const double dt = 1.1439999938011169 - 1.0759999752044678;
  const Vec2 v = sp::accelerated(Vec2(6.8000030517578125, 0.0), Vec2(0.0, 0.0), dt, 100.0);
  EXPECT_EQ(v.x(), 1.1920928955078125e-06);
  EXPECT_EQ(v.y(), 0.0);
}

TEST(SinglePrecision, AChangeWithinTheLimitReachesTheRoundedTarget) {
  // Java, same leg: from -2.3841864e-7 (a residue) towards 12.5 along pi over 0.125 s: exactly the target,
  // whose y component comes from pi rounded up to 3.1415927.
  const Vec2 target = sp::target(12.5, sp::direction(M_PI));
  EXPECT_EQ(target.x(), -12.5);
  EXPECT_EQ(target.y(), static_cast<double>(-1.0927847e-6f));
  const Vec2 v = sp::accelerated(Vec2(-2.3841863594498136e-07, 4.494256190617184e-14), target, 0.125, 100.0);
  EXPECT_EQ(v, target);
}

TEST(SinglePrecision, HeadingsAreStoredInZeroToTwoPi) {
  const double rounded_first = static_cast<float>(-M_PI / 2);
  EXPECT_EQ(sp::heading(-M_PI / 2), static_cast<float>(rounded_first + 2.0 * M_PI));
  EXPECT_EQ(sp::heading(0.0), 0.0f);
  EXPECT_GE(sp::heading(-1e-9), 0.0f);
}

}  // namespace
}  // namespace ei
