#include "best_evade.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace ei {
namespace {

const MapRect kMap;  // 200 x 300

Centres centres_of(std::initializer_list<std::array<double, 2>> points) {
  Centres c(points.size(), 2);
  int i = 0;
  for (const auto& p : points) c.row(i++) << p[0], p[1];
  return c;
}

double heading_for(const Vec2& p, std::initializer_list<std::array<double, 2>> neighbours, bool quirk = true,
                   double current = 0.3) {
  const Centres c = centres_of(neighbours);
  BestEvadeOptions options;
  options.south_wall_quirk = quirk;
  return best_evade_heading(p, current, c, Radii::Constant(c.rows(), 4.0), kMap, options);
}

TEST(BestEvade, NoNeighboursKeepsTheHeadingEvenByAWall) {
  EXPECT_EQ(heading_for(Vec2(100, 150), {}), 0.3);
  EXPECT_EQ(heading_for(Vec2(3, 3), {}), 0.3);
  EXPECT_EQ(lowest_cost_gap_bisector({}, -2.5), -2.5);
}

TEST(BestEvade, SingleNeighbourPointsStraightAway) {
  EXPECT_DOUBLE_EQ(heading_for(Vec2(100, 150), {{110, 150}}), M_PI);  // wrapped to +pi, not -pi
  EXPECT_DOUBLE_EQ(heading_for(Vec2(100, 150), {{100, 158}}), -M_PI / 2.0);
  EXPECT_NEAR(heading_for(Vec2(100, 150), {{93, 143}}), M_PI / 4.0, 1e-12);
}

TEST(BestEvade, TwoSymmetricNeighboursSendTheRobotBetweenThemBackwards) {
  // Neighbours at +-45 degrees: the gap behind (270 degrees wide) beats the one in front (90 degrees).
  EXPECT_NEAR(heading_for(Vec2(100, 150), {{107, 157}, {107, 143}}), M_PI, 1e-12);
  // At 0 and 90 degrees: bisector of the 270-degree gap is 225 degrees = -3pi/4.
  EXPECT_NEAR(heading_for(Vec2(100, 150), {{110, 150}, {100, 160}}), -0.75 * M_PI, 1e-12);
}

TEST(BestEvade, CostFavoursSmallDistantObstaclesOverWidth) {
  // Gaps: A-B 8/(5*1) = 1.6; B-C 4.25/(27.5*0.5) = 0.31; C-D 0.5/(50*1) = 0.01; D-A 4.25/(27.5*3.78) = 0.041.
  // The narrow gap between the two small far obstacles wins over the widest gap.
  const std::vector<GapObstacle> obstacles = {{0.5, 50.0, 2.5}, {8.0, 5.0, 0.0}, {0.5, 50.0, 1.5}, {8.0, 5.0, 1.0}};
  EXPECT_NEAR(lowest_cost_gap_bisector(obstacles, 0.0), 2.0, 1e-12);
}

TEST(WallPseudoObstacles, CornerChordsAndBearings) {
  BestEvadeOptions options;  // radius 12, quirk on
  const auto walls = wall_pseudo_obstacles(Vec2(5, 6), kMap, options);
  ASSERT_EQ(walls.size(), 2u);  // west (5 away) and south (6 away); east and north are far
  EXPECT_DOUBLE_EQ(walls[0].bearing, M_PI);
  EXPECT_DOUBLE_EQ(walls[0].distance, 5.0);
  EXPECT_DOUBLE_EQ(walls[0].size, 2.0 * std::sqrt(144.0 - 25.0));
  EXPECT_DOUBLE_EQ(walls[1].bearing, 1.5 * M_PI);
  EXPECT_DOUBLE_EQ(walls[1].distance, 6.0);
  EXPECT_DOUBLE_EQ(walls[1].size, 2.0 * std::sqrt(144.0 - 36.0));
  options.south_wall_quirk = false;
  EXPECT_DOUBLE_EQ(wall_pseudo_obstacles(Vec2(5, 6), kMap, options)[1].bearing, -0.5 * M_PI);

  const auto far_corner = wall_pseudo_obstacles(Vec2(190, 299), kMap, options);
  ASSERT_EQ(far_corner.size(), 2u);
  EXPECT_DOUBLE_EQ(far_corner[0].bearing, 0.0);
  EXPECT_DOUBLE_EQ(far_corner[0].size, 2.0 * std::sqrt(144.0 - 100.0));
  EXPECT_DOUBLE_EQ(far_corner[1].bearing, 0.5 * M_PI);
  EXPECT_DOUBLE_EQ(far_corner[1].distance, 1.0);
  EXPECT_TRUE(wall_pseudo_obstacles(Vec2(100, 150), kMap, options).empty());
  EXPECT_TRUE(wall_pseudo_obstacles(Vec2(12, 150), kMap, options).empty());  // exactly 12 away is not closer
}

TEST(BestEvade, CornerWallsPushTheRobotOut) {
  // Robot at (5, 6) with a neighbour 10 east. Clean gaps: [-pi/2, 0] cost 14.39/(8*pi/2) = 1.15,
  // [0, pi] 14.91/(7.5*pi) = 0.63, [pi, 3pi/2] 21.30/(5.5*pi/2) = 2.47: north (pi/2) wins. The quirk reorders the
  // south wall to 3pi/2 but the gaps are the same, so both modes agree.
  EXPECT_NEAR(heading_for(Vec2(5, 6), {{15, 6}}, false), M_PI / 2.0, 1e-12);
  EXPECT_NEAR(heading_for(Vec2(5, 6), {{15, 6}}, true), M_PI / 2.0, 1e-12);
}

TEST(BestEvade, SouthWallQuirkNegativeGapWins) {
  // Robot 6 above the south wall; neighbour S 5 away at bearing -2 rad, neighbour N 10 away due north.
  const Vec2 p(100, 6);
  const std::array<double, 2> south_west{100 + 5 * std::cos(-2.0), 6 + 5 * std::sin(-2.0)};
  const std::array<double, 2> north{100, 16};
  // Quirk: order -2, pi/2, 3pi/2 (wall), then -2 + 2pi. The last gap runs backwards (width -0.43), so its cost is
  // negative and it wins: bisector (3pi/2 + 2pi - 2)/2 = 7pi/4 - 1, wrapped to -pi/4 - 1, pointing into the wall.
  EXPECT_NEAR(heading_for(p, {south_west, north}, true), -M_PI / 4.0 - 1.0, 1e-12);
  // Clean: order -2, -pi/2 (wall), pi/2. Costs 6.10, 0.57 and 8/(7.5*2.71) = 0.39: the gap from pi/2 round to
  // -2 + 2pi wins, bisector 5pi/4 - 1 (north-west, away from the wall and the neighbour).
  EXPECT_NEAR(heading_for(p, {south_west, north}, false), 1.25 * M_PI - 1.0, 1e-12);
}

TEST(BestEvade, CoincidentNeighbourGivesNoNaN) {
  const double alone = heading_for(Vec2(100, 150), {{100, 150}});
  EXPECT_TRUE(std::isfinite(alone));
  EXPECT_DOUBLE_EQ(alone, M_PI);  // bearing atan2(0, 0) = 0; its only gap costs 8/0, kept as the sole choice
  // With a second neighbour north the mean distances are 5, so the costs are finite: [0, pi/2] 8/(5*pi/2) = 1.02
  // loses to [pi/2, 2pi] 8/(5*3pi/2) = 0.34, bisector 5pi/4 = -3pi/4.
  const double two = heading_for(Vec2(100, 150), {{100, 150}, {100, 160}});
  EXPECT_NEAR(two, -0.75 * M_PI, 1e-12);
}

}  // namespace
}  // namespace ei
