#include "dynamic_window.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace ei {
namespace {

const MapRect kMap;  // 200 x 300

struct Obstacles {
  Centres centres = Centres(0, 2);
  Centres velocities = Centres(0, 2);
  Radii radii = Radii(0);

  void add(double x, double y, double vx = 0.0, double vy = 0.0, double r = 4.0) {
    const auto n = centres.rows();
    centres.conservativeResize(n + 1, 2);
    velocities.conservativeResize(n + 1, 2);
    radii.conservativeResize(n + 1);
    centres.row(n) << x, y;
    velocities.row(n) << vx, vy;
    radii[n] = r;
  }
};

DynamicWindowResult evaluate(const Vec2& p, const Vec2& v, const Vec2& goal, const Obstacles& o,
                             const DynamicWindowParams& params = DynamicWindowParams{}) {
  return evaluate_dynamic_window(p, v, 4.0, goal, o.centres, o.velocities, o.radii, kMap, params);
}

TEST(DynamicWindow, OpenFieldFromRestHeadsToGoalAtMaxReachableSpeed) {
  // From rest the window reaches |v| <= 100 * 0.25 = 25, i.e. speeds 10 and 20 of the 10..50 ladder.
  // Heading 0 at 20: goal term 1, clearance 76 capped to 24 -> 1, speed term 0.5 * 20/50 = 0.2.
  const auto r = evaluate(Vec2(100, 150), Vec2(0, 0), Vec2(190, 150), Obstacles{});
  ASSERT_TRUE(r.found);
  EXPECT_EQ(r.heading, 0.0);
  EXPECT_DOUBLE_EQ(r.speed, 20.0);
  EXPECT_DOUBLE_EQ(r.score, 2.2);
  EXPECT_EQ(r.candidates_kept, 1 + 32 * 2);
}

TEST(DynamicWindow, CruisingReachesFullSpeed) {
  // Already at 25 east: 50 east is exactly on the window's rim and is kept.
  const auto r = evaluate(Vec2(100, 150), Vec2(25, 0), Vec2(190, 150), Obstacles{});
  ASSERT_TRUE(r.found);
  EXPECT_EQ(r.heading, 0.0);
  EXPECT_DOUBLE_EQ(r.speed, 50.0);
  EXPECT_DOUBLE_EQ(r.score, 2.5);
}

TEST(DynamicWindow, WallAheadDiscardsTheFastCandidates) {
  // 16 units to the east wall: at 20 the robot would touch it at 0.8 s, inside the 1 s horizon, as would every
  // heading with 20 cos(h) > 16 (h = 0, +-11.25, +-22.5, +-33.75 degrees): 7 of the 65 candidates go.
  // With clearance weighted, running north at 20 along the wall wins (0.5 + 16/24 + 0.2 = 1.367).
  const auto r = evaluate(Vec2(180, 150), Vec2(0, 0), Vec2(199, 150), Obstacles{});
  ASSERT_TRUE(r.found);
  EXPECT_DOUBLE_EQ(r.heading, M_PI / 2.0);
  EXPECT_DOUBLE_EQ(r.speed, 20.0);
  EXPECT_NEAR(r.score, 0.5 + 16.0 / 24.0 + 0.2, 1e-12);
  EXPECT_EQ(r.candidates_kept, 58);
  // Without the clearance term heading 0 at 10 wins: 1 + 0.1, ahead of 11.25 degrees at 10 (0.9904 + 0.1).
  DynamicWindowParams goal_only;
  goal_only.weight_clearance = 0.0;
  const auto g = evaluate(Vec2(180, 150), Vec2(0, 0), Vec2(199, 150), Obstacles{}, goal_only);
  EXPECT_EQ(g.heading, 0.0);
  EXPECT_DOUBLE_EQ(g.speed, 10.0);
  EXPECT_DOUBLE_EQ(g.score, 1.1);
  EXPECT_EQ(g.candidates_kept, 58);
}

TEST(DynamicWindow, ObstacleAheadDiscardsThatHeading) {
  // Four headings, one speed (10), a window wide enough for all. The obstacle 10 east is hit at 0.2 s when
  // heading east. North keeps clearance 2 (at t = 0) and scores (1 + sin(atan2(10, 50)))/2 + 2/24 + 0.5.
  DynamicWindowParams params;
  params.max_speed = 10.0;
  params.window = 1.0;
  params.headings = 4;
  params.speeds = 1;
  Obstacles o;
  o.add(110, 150);
  const auto r = evaluate(Vec2(100, 150), Vec2(0, 0), Vec2(150, 160), o, params);
  ASSERT_TRUE(r.found);
  EXPECT_DOUBLE_EQ(r.heading, M_PI / 2.0);
  EXPECT_DOUBLE_EQ(r.speed, 10.0);
  EXPECT_NEAR(r.score, 0.5 * (1.0 + 10.0 / std::sqrt(2600.0)) + 2.0 / 24.0 + 0.5, 1e-12);
  EXPECT_EQ(r.candidates_kept, 4);  // rest, north, west, south
  // Without the obstacle, east wins.
  const auto open = evaluate(Vec2(100, 150), Vec2(0, 0), Vec2(150, 160), Obstacles{}, params);
  EXPECT_EQ(open.heading, 0.0);
  EXPECT_EQ(open.candidates_kept, 5);
}

TEST(DynamicWindow, BoxedInAtRestStays) {
  // Four discs 9 away (gap 1) at 90-degree spacing: every heading passes within 9 sin 45 = 6.4 < 8 of one of them.
  Obstacles o;
  o.add(109, 150);
  o.add(100, 159);
  o.add(91, 150);
  o.add(100, 141);
  const auto r = evaluate(Vec2(100, 150), Vec2(0, 0), Vec2(190, 150), o);
  ASSERT_TRUE(r.found);
  EXPECT_EQ(r.speed, 0.0);
  EXPECT_EQ(r.candidates_kept, 1);
  EXPECT_DOUBLE_EQ(r.score, 0.5 + 1.0 / 24.0);  // neutral goal term, clearance 1
}

TEST(DynamicWindow, AllBlockedFindsNothing) {
  // Overlapping an obstacle already: every candidate collides at t = 0.
  Obstacles overlap;
  overlap.add(106, 150);
  auto r = evaluate(Vec2(100, 150), Vec2(0, 0), Vec2(190, 150), overlap);
  EXPECT_FALSE(r.found);
  EXPECT_EQ(r.candidates_kept, 0);
  // No acceleration: only standing still is reachable, and an obstacle comes at 50 from 20 away (touch at 0.24 s).
  DynamicWindowParams frozen;
  frozen.max_accel = 0.0;
  Obstacles incoming;
  incoming.add(120, 150, -50, 0);
  r = evaluate(Vec2(100, 150), Vec2(0, 0), Vec2(190, 150), incoming, frozen);
  EXPECT_FALSE(r.found);
  EXPECT_EQ(r.candidates_kept, 0);
  // The same without the obstacle keeps the single resting candidate.
  r = evaluate(Vec2(100, 150), Vec2(0, 0), Vec2(190, 150), Obstacles{}, frozen);
  EXPECT_TRUE(r.found);
  EXPECT_EQ(r.speed, 0.0);
  EXPECT_EQ(r.candidates_kept, 1);
}

TEST(DynamicWindow, MovingObstacleClearanceUsesClosestApproach) {
  // One heading (east), one speed: the robot moves 10 east while an obstacle crosses northwards on x = 110 from
  // (110, 138) at 12. Relative position (10, -12), velocity (-10, 12): they meet at t = 1, so east is discarded.
  DynamicWindowParams params;
  params.max_speed = 10.0;
  params.window = 1.0;
  params.headings = 1;
  params.speeds = 1;
  Obstacles o;
  o.add(110, 138, 0, 12);
  auto r = evaluate(Vec2(100, 150), Vec2(0, 0), Vec2(190, 150), o, params);
  EXPECT_EQ(r.candidates_kept, 1);
  EXPECT_EQ(r.speed, 0.0);
  // Slower crossing (from (110, 120) at 10): relative (10, -30) + t(-10, 10): closest at t = 2, clamped to the
  // horizon 1: separation |(0, -20)| = 20, gap 12 -> clearance term 12/24 = 0.5. Resting: the obstacle passes
  // at closest t = 3 -> clamped 1: |(10, -20)| = 22.36, gap 14.36.
  o = Obstacles{};
  o.add(110, 120, 0, 10);
  r = evaluate(Vec2(100, 150), Vec2(0, 0), Vec2(190, 150), o, params);
  ASSERT_TRUE(r.found);
  EXPECT_EQ(r.speed, 10.0);
  EXPECT_NEAR(r.score, 1.0 + 0.5 + 0.5, 1e-12);
}

}  // namespace
}  // namespace ei
