#include "neighbour_grid.hpp"

#include "random_scene.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <stdexcept>
#include <utility>

namespace ei {
namespace {

using Pairs = std::vector<std::array<std::int32_t, 2>>;

// The header's definition, as a plain double loop.
bool within(const Centres& c, const Radii& r, int i, int j, double gap) {
  return (c.row(i) - c.row(j)).norm() - r[i] - r[j] <= gap;
}

Pairs brute_force_pairs(const Centres& c, const Radii& r, double gap) {
  Pairs pairs;
  for (int i = 0; i < c.rows(); ++i)
    for (int j = i + 1; j < c.rows(); ++j)
      if (within(c, r, i, j, gap)) pairs.push_back({i, j});
  return pairs;
}

TEST(NeighbourGrid, DimensionsCoverTheMap) {
  const NeighbourGrid grid(MapRect{200.0, 300.0}, 12.0);
  EXPECT_EQ(grid.columns(), 17);  // ceil(200 / 12)
  EXPECT_EQ(grid.rows(), 25);     // 300 / 12
  EXPECT_DOUBLE_EQ(grid.cell_size(), 12.0);
}

TEST(NeighbourGrid, RejectsNonPositiveCellSize) {
  EXPECT_THROW(NeighbourGrid(MapRect{}, 0.0), std::invalid_argument);
  EXPECT_THROW(NeighbourGrid(MapRect{}, -1.0), std::invalid_argument);
}

TEST(NeighbourGrid, CandidatesIncludeEveryDiscInReachAndOutOfMapDiscs) {
  const MapRect map;
  Centres c(4, 2);
  c << 5.0, 5.0,  // inside, cell (0, 0)
      -50.0, -50.0,  // far outside the south-west corner: filed in cell (0, 0)
      199.0, 299.0,  // north-east corner
      250.0, 150.0;  // outside east
  NeighbourGrid grid(map, 10.0);
  grid.rebuild(c);
  std::vector<std::int32_t> seen;
  grid.for_each_candidate(Vec2(-49.0, -50.0), 2.0, [&](std::int32_t i) { seen.push_back(i); });
  EXPECT_EQ(seen, (std::vector<std::int32_t>{0, 1}));  // cell (0, 0) holds both, in index order
  seen.clear();
  grid.for_each_candidate(Vec2(245.0, 150.0), 6.0, [&](std::int32_t i) { seen.push_back(i); });
  EXPECT_EQ(seen, (std::vector<std::int32_t>{3}));
}

// The fleet's neighbour lists come from this sweep: with cells at least `reach` wide, every pair of discs
// within `reach` must be offered exactly once, whatever the scene, including discs outside the map and a
// subset rebuild.
TEST(NeighbourGrid, AdjacentBlocksOfferEveryPairWithinReachOnce) {
  const MapRect map{200.0, 300.0};
  const double reach = 22.7;
  for (std::uint64_t seed = 0; seed < 5; ++seed) {
    test::DiscScene scene = test::random_discs(seed, 150, map);
    scene.centres.row(0) << -40.0, 320.0;  // outside the map: filed in a border cell
    std::vector<std::int32_t> members;
    for (std::int32_t i = 0; i < 150; ++i)
      if (i % 7 != 3) members.push_back(i);  // a subset, as the stored-bucket grid files
    NeighbourGrid grid(map, reach);
    grid.rebuild(scene.centres, members);
    std::map<std::pair<std::int32_t, std::int32_t>, int> offered;
    grid.for_each_adjacent_block([&](const std::int32_t* first, std::int32_t a0, std::int32_t a1, std::int32_t b0,
                                     std::int32_t b1, bool same_cell) {
      for (std::int32_t a = a0; a < a1; ++a)
        for (std::int32_t b = same_cell ? a + 1 : b0; b < b1; ++b)
          ++offered[{std::min(first[a], first[b]), std::max(first[a], first[b])}];
    });
    for (const auto& [pair, times] : offered) EXPECT_EQ(times, 1) << pair.first << "-" << pair.second;
    for (std::size_t x = 0; x < members.size(); ++x) {
      for (std::size_t y = x + 1; y < members.size(); ++y) {
        const std::int32_t i = members[x], j = members[y];
        if ((scene.centres.row(i) - scene.centres.row(j)).norm() <= reach) {
          EXPECT_EQ(offered.count({i, j}), 1u) << "seed " << seed << ": " << i << "-" << j << " missed";
        }
      }
    }
  }
}

TEST(PairsWithin, HandComputedTouchingAndGaps) {
  const MapRect map;
  Centres c(4, 2);
  c << 10.0, 10.0, 18.0, 10.0, 30.0, 10.0, 10.0, 30.0;
  Radii r(4);
  r << 4.0, 4.0, 4.0, 4.0;
  // 0-1 touch (gap 0), 1-2 are 4 apart, 0-3 are 12 apart, 0-2 are 12 apart, 1-3 are 13.54 apart.
  EXPECT_EQ(pairs_within(c, r, map, 0.0), (Pairs{{0, 1}}));
  EXPECT_EQ(pairs_within(c, r, map, 4.0), (Pairs{{0, 1}, {1, 2}}));
  EXPECT_EQ(pairs_within(c, r, map, 12.0), (Pairs{{0, 1}, {0, 2}, {0, 3}, {1, 2}}));
  EXPECT_EQ(pairs_within(c, r, map, -0.5), (Pairs{}));
}

TEST(PairsWithin, MatchesBruteForceOnSmallScenes) {
  const MapRect map;
  for (int n : {0, 1, 2, 5, 47, 48, 49, 100}) {
    const auto scene = test::random_discs(100 + n, n, map);
    for (double gap : {-2.0, 0.0, 4.0, 30.0})
      EXPECT_EQ(pairs_within(scene.centres, scene.radii, map, gap), brute_force_pairs(scene.centres, scene.radii, gap))
          << "n=" << n << " gap=" << gap;
  }
}

TEST(PairsWithin, MatchesBruteForceOnLargeScenes) {
  const MapRect map;
  for (std::uint64_t seed : {1, 2, 3}) {
    const auto scene = test::random_discs(seed, 3000, map);
    for (double gap : {-1.0, 0.0, 1.5, 4.0}) {
      const Pairs expected = brute_force_pairs(scene.centres, scene.radii, gap);
      ASSERT_FALSE(expected.empty());
      EXPECT_EQ(pairs_within(scene.centres, scene.radii, map, gap), expected) << "seed=" << seed << " gap=" << gap;
    }
  }
}

TEST(PairsWithin, MatchesBruteForceOnASparseWideMap) {
  const MapRect map{2000.0, 1000.0};
  const auto scene = test::random_discs(7, 4000, map, 0.0, 1.0);
  for (double gap : {0.0, 3.0, 25.0})
    EXPECT_EQ(pairs_within(scene.centres, scene.radii, map, gap), brute_force_pairs(scene.centres, scene.radii, gap));
}

TEST(PairsWithin, GapBelowMinusTwoRadiiFindsNothing) {
  const MapRect map;
  const auto scene = test::random_discs(5, 500, map, 1.0, 2.0);
  EXPECT_TRUE(pairs_within(scene.centres, scene.radii, map, -4.5).empty());
}

TEST(PairsWithin, HundredThousandDiscsAgreeWithPerDiscBruteForce) {
  const MapRect map{2000.0, 3000.0};
  const auto scene = test::random_discs(11, 100000, map, 1.0, 4.0);
  const double gap = 2.0;
  const Pairs pairs = pairs_within(scene.centres, scene.radii, map, gap);
  ASSERT_TRUE(std::is_sorted(pairs.begin(), pairs.end()));
  // Check a sample of discs exhaustively: their partner lists must equal a scan over all discs.
  for (int i = 0; i < 100000; i += 997) {
    std::vector<std::int32_t> expected, got;
    for (int j = i + 1; j < 100000; ++j)
      if (within(scene.centres, scene.radii, i, j, gap)) expected.push_back(j);
    const auto lo = std::lower_bound(pairs.begin(), pairs.end(), std::array<std::int32_t, 2>{i, 0});
    for (auto it = lo; it != pairs.end() && (*it)[0] == i; ++it) got.push_back((*it)[1]);
    EXPECT_EQ(got, expected) << "disc " << i;
  }
}

TEST(NeighboursOf, MatchesBruteForceWithExclusion) {
  const MapRect map;
  const auto scene = test::random_discs(21, 2000, map);
  const double max_radius = scene.radii.maxCoeff();
  NeighbourGrid grid(map, 2.0 * max_radius + 4.0);
  grid.rebuild(scene.centres);
  Random rng(22);
  for (int q = 0; q < 300; ++q) {
    const std::int32_t self = q % 2 == 0 ? static_cast<std::int32_t>(rng.uniform(0.0, 2000.0)) : -1;
    const Vec2 centre = self >= 0 ? Vec2(scene.centres.row(self).transpose())
                                  : Vec2(rng.uniform(-20.0, 220.0), rng.uniform(-20.0, 320.0));
    const double radius = self >= 0 ? scene.radii[self] : rng.uniform(0.0, 8.0);
    const double gap = rng.uniform(-1.0, 10.0);  // reaches beyond one cell as well
    std::vector<std::int32_t> expected;
    for (std::int32_t j = 0; j < 2000; ++j)
      if (j != self && (centre - scene.centres.row(j).transpose()).norm() - radius - scene.radii[j] <= gap)
        expected.push_back(j);
    EXPECT_EQ(neighbours_of(grid, scene.centres, scene.radii, max_radius, centre, radius, gap, self), expected)
        << "query " << q;
  }
}

TEST(NeighboursOf, HandComputed) {
  const MapRect map;
  Centres c(3, 2);
  c << 50.0, 50.0, 58.0, 50.0, 50.0, 61.0;
  Radii r(3);
  r << 4.0, 4.0, 4.0;
  NeighbourGrid grid(map, 12.0);
  grid.rebuild(c);
  EXPECT_EQ(neighbours_of(grid, c, r, 4.0, Vec2(50.0, 50.0), 4.0, 0.0, 0), (std::vector<std::int32_t>{1}));
  EXPECT_EQ(neighbours_of(grid, c, r, 4.0, Vec2(50.0, 50.0), 4.0, 3.0, 0), (std::vector<std::int32_t>{1, 2}));
  EXPECT_EQ(neighbours_of(grid, c, r, 4.0, Vec2(50.0, 50.0), 4.0, 3.0), (std::vector<std::int32_t>{0, 1, 2}));
}

}  // namespace
}  // namespace ei
