// The reference quadtree's shape (split at 12 discs in a leaf, merge below 8 in four leaf children, once
// per rebalance, discs refiled as they move) and what its lenient descent reaches, on hand-placed discs.
#include "reference_quadtree.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace ei {
namespace {

// n discs spread over the quadrant x < 100, y < 150 of a 200 x 300 map, then `elsewhere` in the opposite one.
Centres spread(int n, int elsewhere = 0) {
  Centres c(n + elsewhere, 2);
  for (int i = 0; i < n; ++i) c.row(i) << 10.0 + 7.0 * i, 20.0 + 9.0 * i;
  for (int i = 0; i < elsewhere; ++i) c.row(n + i) << 150.0 + i, 250.0;
  return c;
}

// A tree over the discs, each filed where it stands, then rebalanced once.
ReferenceQuadtree tree_of(const Centres& centres) {
  ReferenceQuadtree tree(MapRect{200.0, 300.0}, centres.rows());
  for (Eigen::Index i = 0; i < centres.rows(); ++i) tree.moved(static_cast<int>(i), row_of(centres, i));
  tree.rebalance(centres);
  return tree;
}

TEST(ReferenceQuadtree, StaysOneLeafBelowTheSplitThresholdAndSeesEverything) {
  const ReferenceQuadtree tree = tree_of(spread(11));
  EXPECT_EQ(tree.leaf_count(), 1);
  EXPECT_TRUE(tree.reaches(Vec2(5.0, 5.0), 16.0, Vec2(195.0, 295.0)));
}

TEST(ReferenceQuadtree, SplitsAtTwelveAndRecursesInTheSameRebalance) {
  // All twelve lie in the (left, top) quadrant: the root splits, then that quadrant holds 12 and splits too.
  EXPECT_EQ(tree_of(spread(12)).leaf_count(), 7);
}

TEST(ReferenceQuadtree, TheLenientDescentFollowsTheAskersPosition) {
  const ReferenceQuadtree tree = tree_of(spread(6, 6));  // the root splits once; 6 and 6 stay below 12
  ASSERT_EQ(tree.leaf_count(), 4);
  const Vec2 asker(20.0, 20.0);
  EXPECT_TRUE(tree.reaches(asker, 16.0, Vec2(90.0, 140.0)));    // the asker's own quadrant
  EXPECT_FALSE(tree.reaches(asker, 16.0, Vec2(180.0, 280.0)));  // across both midlines
  EXPECT_FALSE(tree.reaches(asker, 16.0, Vec2(180.0, 20.0)));   // right of x = 100, asker 80 short of it
  // Within the lenience of a midline, the neighbouring quadrant is reached: 86 + 16 >= 100.
  EXPECT_TRUE(tree.reaches(Vec2(86.0, 20.0), 16.0, Vec2(180.0, 20.0)));
  EXPECT_FALSE(tree.reaches(Vec2(83.0, 20.0), 16.0, Vec2(180.0, 20.0)));
}

TEST(ReferenceQuadtree, MovedDiscsAreRefiledAndSparseQuadrantsMergeBelowEight) {
  Centres centres = spread(12);
  ReferenceQuadtree tree = tree_of(centres);
  ASSERT_EQ(tree.leaf_count(), 7);
  // Four discs leave for the (right, bottom) quadrant: 8 remain in (left, top), not below 8, so it stays split.
  for (int i = 0; i < 4; ++i) {
    centres.row(i) << 150.0 + i, 250.0;
    tree.moved(i, row_of(centres, i));
  }
  tree.rebalance(centres);
  EXPECT_EQ(tree.leaf_count(), 7);
  // One more: 7 remain, and the quadrant's four leaves merge.
  centres.row(4) << 160.0, 250.0;
  tree.moved(4, row_of(centres, 4));
  tree.rebalance(centres);
  EXPECT_EQ(tree.leaf_count(), 4);
}

TEST(ReferenceQuadtree, ARebalanceAfterNoRefilingKeepsTheShapeAndARefilingRebalancesAgain) {
  Centres centres = spread(6, 6);
  ReferenceQuadtree tree = tree_of(centres);
  ASSERT_EQ(tree.leaf_count(), 4);
  tree.rebalance(centres);  // nothing moved
  centres.row(0) << 11.0, 21.0;  // within its leaf
  tree.moved(0, row_of(centres, 0));
  tree.rebalance(centres);
  EXPECT_EQ(tree.leaf_count(), 4);
  // The six discs of the (right, bottom) quadrant move to the (left, top) one, which then holds 12 and splits.
  for (int i = 6; i < 12; ++i) {
    centres.row(i) << 60.0 + i, 100.0;
    tree.moved(i, row_of(centres, i));
  }
  tree.rebalance(centres);
  EXPECT_EQ(tree.leaf_count(), 7);
}

}  // namespace
}  // namespace ei
