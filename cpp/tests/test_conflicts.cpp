#include "conflicts.hpp"

#include "random_scene.hpp"

#include <gtest/gtest.h>

namespace ei {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Owns the arrays a Scene views.
struct SceneData {
  Centres robots;
  Radii robot_radii;
  Centres buckets;
  Radii bucket_radii;
  MapRect map;
  Scene view() const { return Scene{robots, robot_radii, buckets, bucket_radii, map}; }
};

SceneData two_lists(std::initializer_list<std::array<double, 2>> robots, std::initializer_list<std::array<double, 2>> buckets) {
  SceneData s{Centres(robots.size(), 2), Radii::Constant(robots.size(), 4.0), Centres(buckets.size(), 2),
              Radii::Constant(buckets.size(), 4.0), MapRect{}};
  int i = 0;
  for (const auto& p : robots) s.robots.row(i++) << p[0], p[1];
  i = 0;
  for (const auto& p : buckets) s.buckets.row(i++) << p[0], p[1];
  return s;
}

void expect_obstacle(const Obstacle& o, ObjectKind kind, std::int32_t index, double distance) {
  EXPECT_EQ(o.kind, kind);
  EXPECT_EQ(o.index, index);
  EXPECT_NEAR(o.distance, distance, 1e-12);
}

TEST(RelativeBearing, WrapsToHalfOpenRange) {
  const Vec2 o(0.0, 0.0);
  EXPECT_DOUBLE_EQ(relative_bearing(o, 0.0, Vec2(0.0, 1.0)), M_PI / 2.0);
  EXPECT_DOUBLE_EQ(relative_bearing(o, M_PI / 2.0, Vec2(-1.0, 0.0)), M_PI / 2.0);
  EXPECT_DOUBLE_EQ(relative_bearing(o, 0.0, Vec2(-1.0, 0.0)), M_PI);
  EXPECT_DOUBLE_EQ(relative_bearing(o, M_PI, Vec2(1.0, 0.0)), M_PI);  // -pi maps to +pi
  EXPECT_NEAR(relative_bearing(o, 3.0 * M_PI, Vec2(1.0, 1.0)), -0.75 * M_PI, 1e-12);
  EXPECT_NEAR(relative_bearing(Vec2(5.0, 5.0), -M_PI / 4.0, Vec2(5.0, 6.0)), 0.75 * M_PI, 1e-12);
}

TEST(NearestInCone, HandComputed) {
  // Robot 0 at (100, 100) heading east; the cone half-angle is pi/4 + 0.5 = 1.2854 rad (73.6 degrees).
  auto s = two_lists({{100.0, 100.0},
                      {110.0, 100.0},                                           // 1: dead ahead, 10 away
                      {100.0 + 9.0 * std::cos(1.25), 100.0 + 9.0 * std::sin(1.25)},  // 2: 9 away at 71.6 deg: inside
                      {100.0 + 5.0 * std::cos(1.32), 100.0 - 5.0 * std::sin(1.32)},  // 3: 5 away at -75.6 deg: outside
                      {95.0, 100.0}},                                           // 4: behind
                     {{104.0, 100.0}, {100.0, 100.0}});
  const ConeRule rule;
  const InteractionMask mask;
  expect_obstacle(nearest_in_cone(s.view(), 0, 0.0, -1, rule, mask), ObjectKind::kRobot, 2, 9.0);
  // Carrying bucket 1 (under the robot, skipped): bucket 0 at 4 units is now the nearest.
  expect_obstacle(nearest_in_cone(s.view(), 0, 0.0, 1, rule, mask), ObjectKind::kBucket, 0, 4.0);
  // Without the bucket interaction, or without a carried bucket, buckets are ignored.
  expect_obstacle(nearest_in_cone(s.view(), 0, 0.0, 1, rule, InteractionMask{true, false}), ObjectKind::kRobot, 2, 9.0);
  // Robots off: only buckets remain.
  EXPECT_EQ(nearest_in_cone(s.view(), 0, 0.0, -1, rule, InteractionMask{false, true}).kind, ObjectKind::kNone);
  // Turned to face west: robot 4 at 5 units.
  expect_obstacle(nearest_in_cone(s.view(), 0, M_PI, -1, rule, mask), ObjectKind::kRobot, 4, 5.0);
  // The look-ahead is strict: robot 1 at exactly 10 is no conflict with lookahead 10 (robot 2 at 9 still is).
  ConeRule short_rule;
  short_rule.lookahead = 9.0;
  EXPECT_EQ(nearest_in_cone(s.view(), 0, 0.0, -1, short_rule, mask).kind, ObjectKind::kNone);
}

TEST(NearestInCone, TiesGoToLowerKindThenLowerIndex) {
  auto s = two_lists({{50.0, 50.0}, {50.0, 58.0}, {58.0, 50.0}}, {{50.0, 58.0}, {0.0, 0.0}});
  // Heading pi/4: robots 1 and 2 are both 8 away, 45 degrees off; bucket 0 ties with robot 1.
  expect_obstacle(nearest_in_cone(s.view(), 0, M_PI / 4.0, 1, ConeRule{}, InteractionMask{}), ObjectKind::kRobot, 1, 8.0);
  expect_obstacle(nearest_in_cone(s.view(), 0, M_PI / 4.0, 1, ConeRule{}, InteractionMask{false, true}),
                  ObjectKind::kBucket, 0, 8.0);
}

TEST(NearestInCone, WallsCountOnlyWhenTheRuleSaysSo) {
  auto s = two_lists({{195.0, 150.0}, {100.0, 100.0}}, {});
  ConeRule rule;
  EXPECT_EQ(nearest_in_cone(s.view(), 0, 0.0, -1, rule, InteractionMask{}).kind, ObjectKind::kNone);
  rule.walls = true;
  expect_obstacle(nearest_in_cone(s.view(), 0, 0.0, -1, rule, InteractionMask{}), ObjectKind::kWall,
                  static_cast<std::int32_t>(Wall::kEast), 5.0);
  // Facing north the east wall is 90 degrees off: outside the cone.
  EXPECT_EQ(nearest_in_cone(s.view(), 0, M_PI / 2.0, -1, rule, InteractionMask{}).kind, ObjectKind::kNone);
  // Near the south-west corner facing south-west: the south wall (3) is nearer than the west wall (7).
  auto corner = two_lists({{7.0, 3.0}}, {});
  expect_obstacle(nearest_in_cone(corner.view(), 0, -0.75 * M_PI, -1, rule, InteractionMask{}), ObjectKind::kWall,
                  static_cast<std::int32_t>(Wall::kSouth), 3.0);
}

// An independent statement of the rule for the random comparison.
Obstacle reference_cone(const SceneData& s, int robot, double heading, int carried, const ConeRule& rule,
                        const InteractionMask& mask) {
  Obstacle best;
  const Vec2 p = s.robots.row(robot).transpose();
  auto consider = [&](ObjectKind kind, int index, double distance, double bearing) {
    double off = std::fmod(bearing - heading, 2.0 * M_PI);
    if (off > M_PI) off -= 2.0 * M_PI;
    if (off <= -M_PI) off += 2.0 * M_PI;
    if (std::abs(off) > rule.half_angle || !(distance < rule.lookahead)) return;
    if (distance < best.distance || (distance == best.distance && (kind < best.kind || (kind == best.kind && index < best.index))))
      best = {kind, index, distance};
  };
  auto discs = [&](ObjectKind kind, const Centres& c, int skip) {
    for (int j = 0; j < c.rows(); ++j) {
      if (j == skip) continue;
      const Vec2 d = c.row(j).transpose() - p;
      consider(kind, j, d.norm(), std::atan2(d.y(), d.x()));
    }
  };
  if (mask.robots) discs(ObjectKind::kRobot, s.robots, robot);
  if (carried >= 0 && mask.buckets) discs(ObjectKind::kBucket, s.buckets, carried);
  if (rule.walls) {
    consider(ObjectKind::kWall, 0, std::max(p.x(), 0.0), M_PI);
    consider(ObjectKind::kWall, 1, std::max(s.map.width - p.x(), 0.0), 0.0);
    consider(ObjectKind::kWall, 2, std::max(p.y(), 0.0), -M_PI / 2.0);
    consider(ObjectKind::kWall, 3, std::max(s.map.height - p.y(), 0.0), M_PI / 2.0);
  }
  return best;
}

TEST(NearestInCone, GridMatchesBruteForceOnRandomScenes) {
  const MapRect map;
  for (std::uint64_t seed : {1, 2, 3, 4}) {
    auto robots = test::random_discs(seed, 2500, map, 3.0, 5.0);
    auto buckets = test::random_discs(seed + 100, 1500, map, 3.0, 5.0);
    SceneData s{robots.centres, robots.radii, buckets.centres, buckets.radii, map};
    NeighbourGrid robot_grid(map, 12.0), bucket_grid(map, 7.0);
    robot_grid.rebuild(s.robots);
    bucket_grid.rebuild(s.buckets);
    Random rng(seed + 7);
    int conflicts = 0;
    for (int q = 0; q < 2500; q += 3) {
      ConeRule rule;
      rule.walls = q % 2 == 0;
      rule.lookahead = q % 5 == 0 ? 30.0 : 12.0;  // beyond one cell for the robot grid
      const InteractionMask mask{q % 7 != 0, q % 3 != 0};
      const int carried = q % 4 == 0 ? -1 : static_cast<int>(rng.uniform(0.0, 1500.0));
      const double heading = rng.uniform(-4.0, 4.0);
      const Obstacle brute = nearest_in_cone(s.view(), q, heading, carried, rule, mask);
      const Obstacle fast = nearest_in_cone(s.view(), &robot_grid, &bucket_grid, 0.0, q, heading, carried, rule, mask);
      const Obstacle independent = reference_cone(s, q, heading, carried, rule, mask);
      EXPECT_EQ(fast.kind, brute.kind) << "robot " << q;
      EXPECT_EQ(fast.index, brute.index) << "robot " << q;
      EXPECT_EQ(fast.distance, brute.distance) << "robot " << q;
      EXPECT_EQ(brute.kind, independent.kind) << "robot " << q;
      EXPECT_EQ(brute.index, independent.index) << "robot " << q;
      conflicts += brute.kind != ObjectKind::kNone;
    }
    EXPECT_GT(conflicts, 300);  // the scenes are dense enough to exercise the rule
  }
}

TEST(NearestInCone, PadCoversMotionSinceTheGridWasBuilt) {
  const MapRect map;
  auto robots = test::random_discs(9, 2000, map, 4.0, 4.0);
  SceneData s{robots.centres, robots.radii, Centres(0, 2), Radii(0), map};
  // Fine cells make the candidate square tight, so a robot that moved in from outside it is missed unless the
  // search is widened by the pad.
  NeighbourGrid grid(map, 3.0);
  grid.rebuild(s.robots);
  Random rng(10);
  const double pad = 6.0;  // every robot moves by up to 4 in each axis: at most 5.66
  for (int i = 0; i < s.robots.rows(); ++i) {
    s.robots(i, 0) += rng.uniform(-4.0, 4.0);
    s.robots(i, 1) += rng.uniform(-4.0, 4.0);
  }
  int conflicts = 0;
  for (int q = 0; q < 2000; ++q) {
    const double heading = rng.uniform(-M_PI, M_PI);
    const Obstacle brute = nearest_in_cone(s.view(), q, heading, -1, ConeRule{}, InteractionMask{});
    const Obstacle fast = nearest_in_cone(s.view(), &grid, nullptr, pad, q, heading, -1, ConeRule{}, InteractionMask{});
    EXPECT_EQ(fast.index, brute.index) << "robot " << q;
    EXPECT_EQ(fast.kind, brute.kind) << "robot " << q;
    conflicts += brute.kind != ObjectKind::kNone;
  }
  EXPECT_GT(conflicts, 500);
}

TEST(TimeToCollision, HeadOn) {
  // Gap 20 - 8 = 12 closing at 20 per second.
  EXPECT_DOUBLE_EQ(time_to_collision(Vec2(0, 0), Vec2(10, 0), 4, Vec2(20, 0), Vec2(-10, 0), 4, 1.0), 0.6);
  EXPECT_DOUBLE_EQ(time_to_collision(Vec2(0, 0), Vec2(10, 0), 4, Vec2(20, 0), Vec2(-10, 0), 4, 0.6), 0.6);
}

TEST(TimeToCollision, BeyondHorizon) {
  EXPECT_EQ(time_to_collision(Vec2(0, 0), Vec2(10, 0), 4, Vec2(20, 0), Vec2(-10, 0), 4, 0.59), kInf);
}

TEST(TimeToCollision, PerpendicularPaths) {
  // Robot 2 crosses robot 1's path from the south. Relative position (20, -40), relative velocity (-10, 10):
  // closest approach at t = 3 with separation |(-10, -10)| = 14.1 > 8: a miss.
  EXPECT_EQ(time_to_collision(Vec2(0, 0), Vec2(10, 0), 4, Vec2(20, -40), Vec2(0, 10), 4, 10.0), kInf);
  // From (20, -20) the relative motion is straight at robot 1: 28.28 apart closing at 14.14, touching at 2 - 8/14.14.
  EXPECT_NEAR(time_to_collision(Vec2(0, 0), Vec2(10, 0), 4, Vec2(20, -20), Vec2(0, 10), 4, 10.0),
              2.0 - 8.0 / std::sqrt(200.0), 1e-12);
  // Grazing: relative position (20, -16), relative velocity (-10, 0) passes at distance 16 > 8 without contact.
  EXPECT_EQ(time_to_collision(Vec2(0, 0), Vec2(0, 0), 4, Vec2(20, -16), Vec2(-10, 0), 4, 10.0), kInf);
}

TEST(TimeToCollision, AlreadyTouchingOrOverlapping) {
  EXPECT_EQ(time_to_collision(Vec2(0, 0), Vec2(0, 0), 4, Vec2(5, 0), Vec2(10, 0), 4, 1.0), 0.0);  // even receding
  EXPECT_EQ(time_to_collision(Vec2(0, 0), Vec2(0, 0), 4, Vec2(8, 0), Vec2(0, 0), 4, 1.0), 0.0);   // touching
}

TEST(TimeToCollision, RecedingOrParallel) {
  EXPECT_EQ(time_to_collision(Vec2(0, 0), Vec2(0, 0), 4, Vec2(20, 0), Vec2(10, 0), 4, 100.0), kInf);
  EXPECT_EQ(time_to_collision(Vec2(0, 0), Vec2(5, 5), 4, Vec2(20, 0), Vec2(5, 5), 4, 100.0), kInf);
}

TEST(TimeToWall, HandComputed) {
  const MapRect map;
  Wall which = Wall::kNorth;
  // 200 - 100 - 4 = 96 units to the east wall at 50 per second.
  EXPECT_DOUBLE_EQ(time_to_wall(Vec2(100, 150), Vec2(50, 0), 4, map, 2.0, &which), 1.92);
  EXPECT_EQ(which, Wall::kEast);
  EXPECT_EQ(time_to_wall(Vec2(100, 150), Vec2(50, 0), 4, map, 1.0), kInf);
  // Near the south-west corner moving south-west: south gap 6 at 20 beats west gap 6 at 10.
  EXPECT_DOUBLE_EQ(time_to_wall(Vec2(10, 10), Vec2(-10, -20), 4, map, 1.0, &which), 0.3);
  EXPECT_EQ(which, Wall::kSouth);
  // Resting against the west wall is legal; moving into it collides at once, moving away never.
  EXPECT_EQ(time_to_wall(Vec2(4, 150), Vec2(10, 0), 4, map, 1.0), kInf);
  EXPECT_EQ(time_to_wall(Vec2(4, 150), Vec2(-10, 0), 4, map, 1.0, &which), 0.0);
  EXPECT_EQ(which, Wall::kWest);
  // A disc already past a wall collides at once, whatever it does.
  EXPECT_EQ(time_to_wall(Vec2(100, 298), Vec2(0, -10), 4, map, 1.0, &which), 0.0);
  EXPECT_EQ(which, Wall::kNorth);
  EXPECT_EQ(time_to_wall(Vec2(100, 150), Vec2(0, 0), 4, map, 1e9), kInf);
}

TEST(FirstPredictedCollision, EarliestOfRobotsBucketsAndWalls) {
  auto s = two_lists({{100.0, 100.0}, {120.0, 100.0}, {100.0, 60.0}}, {{100.0, 100.0}, {115.0, 100.0}});
  Centres v(3, 2);
  v << 10.0, 0.0, 0.0, 0.0, 0.0, 10.0;
  // Not carrying: robot 1 at gap 12 closing at 10 touches at 1.2 s. Robot 2 comes north from (100, 60) and
  // passes behind: relative position (0, -40), velocity (-10, 10), closest approach |(-20, -20)| = 28 > 8.
  Obstacle o = first_predicted_collision(s.view(), v, 0, -1, 5.0, false, InteractionMask{});
  EXPECT_EQ(o.kind, ObjectKind::kRobot);
  EXPECT_EQ(o.index, 1);
  EXPECT_NEAR(o.distance, 1.2, 1e-12);
  // Carrying bucket 0: its disc meets bucket 1 (gap 7, closing at 10) at 0.7 s.
  o = first_predicted_collision(s.view(), v, 0, 0, 5.0, false, InteractionMask{});
  EXPECT_EQ(o.kind, ObjectKind::kBucket);
  EXPECT_EQ(o.index, 1);
  EXPECT_NEAR(o.distance, 0.7, 1e-12);
  // Horizon shorter than every contact: none.
  EXPECT_EQ(first_predicted_collision(s.view(), v, 0, 0, 0.5, true, InteractionMask{}).kind, ObjectKind::kNone);
  // Robot 2 heading north at 10 with robots off meets only the north wall: 300 - 60 - 4 = 236 units away.
  o = first_predicted_collision(s.view(), v, 2, -1, 30.0, true, InteractionMask{false, false});
  EXPECT_EQ(o.kind, ObjectKind::kWall);
  EXPECT_EQ(o.index, static_cast<std::int32_t>(Wall::kNorth));
  EXPECT_NEAR(o.distance, 23.6, 1e-12);
}

}  // namespace
}  // namespace ei
