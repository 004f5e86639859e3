// The reference quadtree's shape (split at 12 discs in a leaf, merge below 8 in four leaf children, once
// per rebalance) and what its lenient descent reaches, on hand-placed discs.
#include "reference_quadtree.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace ei {
namespace {

Centres discs(const std::vector<Vec2>& points) {
  Centres c(static_cast<Eigen::Index>(points.size()), 2);
  for (std::size_t i = 0; i < points.size(); ++i) c.row(static_cast<Eigen::Index>(i)) = points[i].transpose();
  return c;
}

// n discs spread over the quadrant x < 100, y < 150 of a 200 x 300 map, plus `elsewhere` in the opposite one.
Centres spread(int n, int elsewhere = 0) {
  std::vector<Vec2> points;
  for (int i = 0; i < n; ++i) points.emplace_back(10.0 + 7.0 * i, 20.0 + 9.0 * i);
  for (int i = 0; i < elsewhere; ++i) points.emplace_back(150.0 + i, 250.0);
  return discs(points);
}

TEST(ReferenceQuadtree, StaysOneLeafBelowTheSplitThresholdAndSeesEverything) {
  ReferenceQuadtree tree(MapRect{200.0, 300.0});
  tree.rebalance(spread(11));
  EXPECT_EQ(tree.leaf_count(), 1);
  EXPECT_TRUE(tree.reaches(Vec2(5.0, 5.0), 16.0, Vec2(195.0, 295.0)));
}

TEST(ReferenceQuadtree, SplitsAtTwelveAndRecursesInTheSameRebalance) {
  ReferenceQuadtree tree(MapRect{200.0, 300.0});
  // All twelve lie in the (left, top) quadrant: the root splits, then that quadrant holds 12 and splits too.
  tree.rebalance(spread(12));
  EXPECT_EQ(tree.leaf_count(), 7);
}

TEST(ReferenceQuadtree, TheLenientDescentFollowsTheAskersPosition) {
  ReferenceQuadtree tree(MapRect{200.0, 300.0});
  tree.rebalance(spread(6, 6));  // 12 in all: the root splits once (6 and 6 stay below the threshold)
  ASSERT_EQ(tree.leaf_count(), 4);
  const Vec2 asker(20.0, 20.0);
  EXPECT_TRUE(tree.reaches(asker, 16.0, Vec2(90.0, 140.0)));     // the asker's own quadrant
  EXPECT_FALSE(tree.reaches(asker, 16.0, Vec2(180.0, 280.0)));   // across both midlines
  EXPECT_FALSE(tree.reaches(asker, 16.0, Vec2(180.0, 20.0)));    // right of x = 100, asker 80 short of it
  // Within the lenience of a midline, the neighbouring quadrant is reached: 86 + 16 >= 100.
  EXPECT_TRUE(tree.reaches(Vec2(86.0, 20.0), 16.0, Vec2(180.0, 20.0)));
  EXPECT_FALSE(tree.reaches(Vec2(83.0, 20.0), 16.0, Vec2(180.0, 20.0)));
}

TEST(ReferenceQuadtree, MergesOnlyBelowEightWithHysteresis) {
  ReferenceQuadtree tree(MapRect{200.0, 300.0});
  tree.rebalance(spread(6, 6));
  ASSERT_EQ(tree.leaf_count(), 4);
  tree.rebalance(spread(4, 4));  // 8 discs: not below 8, the split stays
  EXPECT_EQ(tree.leaf_count(), 4);
  tree.rebalance(spread(4, 3));  // 7: the four leaves merge into the root
  EXPECT_EQ(tree.leaf_count(), 1);
}

}  // namespace
}  // namespace ei
