// The waypoint graph's route search on hand-built graphs with hand-computed answers (docs/greedy-world.md
// section 4): the crowding penalty delays a node without adding up along a path and never counts at the
// destination; loaded robots skip storage but their destination; the replacement test can pick a longer path
// than Dijkstra and lets the later parent win on equal costs; unreachable destinations; the expansion cap; the
// tie priority; the robot counts, the nearest-waypoint query and input validation.
//
// Most graphs put every waypoint at one point, so that the estimate is the crowding penalty alone and every
// total below is a sum of edge weights and penalties that can be read off the edge list.
#include "waypoint_graph.hpp"
#include "waypoint_scene.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace ei {
namespace {

using Edge = test::WeightedEdge;
using test::GraphSpec;

/// Compressed rows of `edges` over `n` waypoints at the origin (these tests give every weight).
GraphSpec spec(int n, const std::vector<Edge>& edges, const std::vector<int>& storage = {}) {
  return test::compressed_rows(Centres::Zero(n, 2), edges, storage);
}

WaypointGraph build(const GraphSpec& s, int max_expansions = WaypointGraph::kDefaultMaxExpansions,
                    std::uint64_t seed = 0) {
  return WaypointGraph(s.positions, s.offsets, s.targets, s.weights, s.storage,
                       WaypointGraph::kDefaultCrowdingPenalty, max_expansions, seed);
}

void expect_invalid(const GraphSpec& s, const std::string& needle, double penalty = 40.0, int cap = 1000) {
  try {
    WaypointGraph(s.positions, s.offsets, s.targets, s.weights, s.storage, penalty, cap, 0);
    ADD_FAILURE() << "no error; expected one naming '" << needle << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

// ------------------------------------------------------------------ crowding penalty

TEST(WaypointGraphSearch, PenaltyMakesTheRobotDetour) {
  // S=0 -> a=1 -> D=3 costs 2; S -> b=2 -> D costs 35. With a robot on a, a's total is 1 + 40 = 41, so b (30)
  // and then D through b (35) are taken first.
  auto g = build(spec(4, {{0, 1, 1}, {1, 3, 1}, {0, 2, 30}, {2, 3, 5}}));
  EXPECT_EQ(g.next_waypoint(0, 3, false), 1);
  g.add_robot(1);
  EXPECT_EQ(g.next_waypoint(0, 3, false), 2);
}

TEST(WaypointGraphSearch, PenaltyDoesNotAddUpAlongAPath) {
  // S=0 -> a1=1 -> a2=2 -> D=4 costs 3 with a robot on each of a1 and a2; S -> b=3 -> D costs 60. In the cost
  // the two penalties would make 83 > 60; in the estimate each only delays its node: S, b (30; opens D at 60),
  // a1 (41), a2 (42; D replaced: 60 > 3), D (3). The route goes through both crowded nodes.
  auto g = build(spec(5, {{0, 1, 1}, {1, 2, 1}, {2, 4, 1}, {0, 3, 30}, {3, 4, 30}}));
  g.add_robot(1);
  g.add_robot(2);
  EXPECT_EQ(g.next_waypoint(0, 4, false), 1);
  // A third robot on a2 delays it to 2 + 80 = 82 > 60: D is taken through b first.
  g.add_robot(2);
  EXPECT_EQ(g.next_waypoint(0, 4, false), 3);
}

TEST(WaypointGraphSearch, CrowdedDestinationIsNotPenalised) {
  // S=0 -> D=1 (10) and S -> y=2 (50), a dead end. With one expansion allowed the search returns towards the
  // node it takes second: D at total 10 whatever its crowding (y if D counted: 10 + 3 * 40 > 50).
  auto g = build(spec(3, {{0, 1, 10}, {0, 2, 50}}), 1);
  g.set_robot_count(1, 3);
  EXPECT_EQ(g.next_waypoint(0, 1, false), 1);
  // The same count on y only delays the dead end further.
  g.set_robot_count(2, 3);
  EXPECT_EQ(g.next_waypoint(0, 1, false), 1);
}

// ------------------------------------------------------------------ storage

TEST(WaypointGraphSearch, LoadedRobotSkipsStorageButItsDestination) {
  // S=0 -> s=1 (storage) -> D=3 costs 2; S -> a=2 -> D costs 10.
  auto g = build(spec(4, {{0, 1, 1}, {1, 3, 1}, {0, 2, 5}, {2, 3, 5}}, {1}));
  EXPECT_EQ(g.next_waypoint(0, 3, false), 1) << "an empty robot drives under stored buckets";
  EXPECT_EQ(g.next_waypoint(0, 3, true), 2) << "a loaded robot goes round";
  EXPECT_EQ(g.next_waypoint(0, 1, true), 1) << "a storage spot is entered as the destination";
}

TEST(WaypointGraphSearch, LoadedRobotCannotReachAStorageDestinationBehindStorage) {
  // S=0 -> s=1 (storage) -> D=2 (storage) is the only way.
  auto g = build(spec(3, {{0, 1, 1}, {1, 2, 1}}, {1, 2}));
  EXPECT_EQ(g.next_waypoint(0, 2, false), 1);
  EXPECT_EQ(g.next_waypoint(0, 2, true), WaypointGraph::kNoWaypoint);
}

// ------------------------------------------------------------------ the replacement test

TEST(WaypointGraphSearch, ReplacementCanPickALongerPathThanDijkstra) {
  // S=0 -> M=1 (1) -> D=3 (1) is the shortest route (2); S -> p=2 (1.5) -> M (1.5) is longer. A robot on M
  // makes M's total 41; p (1.5) is expanded first and offers M at cost 3: 41 > 3 replaces M's parent, so the
  // route found is S, p, M, D (4), where Dijkstra would go S, M, D.
  auto g = build(spec(4, {{0, 1, 1}, {0, 2, 1.5}, {2, 1, 1.5}, {1, 3, 1}}));
  EXPECT_EQ(g.next_waypoint(0, 3, false), 1) << "uncrowded, M (1) is expanded before p (1.5)";
  g.add_robot(1);
  EXPECT_EQ(g.next_waypoint(0, 3, false), 2);
}

TEST(WaypointGraphSearch, OnEqualCostsTheLaterParentWinsWhenTheEstimateIsPositive) {
  // S=0 -> a=1 and S -> b=2 (1 each), both -> M=3 (1), M -> D=4 (1). a and b tie at total 1, so the one with
  // the lower tie priority is expanded first and opens M at cost 2; the other offers cost 2 again.
  const auto s = spec(5, {{0, 1, 1}, {0, 2, 1}, {1, 3, 1}, {2, 3, 1}, {3, 4, 1}});
  for (std::uint64_t seed = 0; seed < 8; ++seed) {
    auto g = build(s, 1000, seed);
    const auto& rank = g.tie_priority();
    const int first = rank[1] < rank[2] ? 1 : 2, second = 3 - first;
    // Uncrowded, M's old total is 2, not more than 2: the first parent stays.
    EXPECT_EQ(g.next_waypoint(0, 4, false), first) << "seed " << seed;
    // With a robot on M its old total is 42 > 2: the later parent replaces it.
    g.add_robot(3);
    EXPECT_EQ(g.next_waypoint(0, 4, false), second) << "seed " << seed;
  }
}

// ------------------------------------------------------------------ ends of the search

TEST(WaypointGraphSearch, UnreachableDestination) {
  // 0 -> 1 -> 2 and 3 -> 0: nothing leads to 3.
  auto g = build(spec(4, {{0, 1, 1}, {1, 2, 1}, {3, 0, 1}}));
  EXPECT_EQ(g.next_waypoint(0, 3, false), WaypointGraph::kNoWaypoint);
  EXPECT_EQ(g.next_waypoint(2, 0, false), WaypointGraph::kNoWaypoint) << "2 has no out-edge";
  EXPECT_EQ(g.next_waypoint(3, 2, false), 0);
}

TEST(WaypointGraphSearch, FromEqualsDestination) {
  auto g = build(spec(2, {{0, 1, 1}, {1, 0, 1}}));
  EXPECT_EQ(g.next_waypoint(1, 1, false), 1);
  EXPECT_EQ(g.next_waypoint(1, 1, true), 1);
}

TEST(WaypointGraphSearch, ExpansionCapStepsTowardsTheNodeJustTaken) {
  // S=0 -> a=1 -> a2=2 -> a3=3 (1 each) is a dead end; S -> b=4 (10) -> D=5 (1). Taken in order S (0), a (1),
  // a2 (2), a3 (3), b (10), D (11).
  const auto s = spec(6, {{0, 1, 1}, {1, 2, 1}, {2, 3, 1}, {0, 4, 10}, {4, 5, 1}});
  EXPECT_EQ(build(s).next_waypoint(0, 5, false), 4);
  EXPECT_EQ(build(s, 0).next_waypoint(0, 5, false), WaypointGraph::kNoWaypoint) << "the cap meets S itself";
  EXPECT_EQ(build(s, 1).next_waypoint(0, 5, false), 1) << "S expanded, then a taken";
  EXPECT_EQ(build(s, 2).next_waypoint(0, 5, false), 1) << "towards a2, through a";
  EXPECT_EQ(build(s, 4).next_waypoint(0, 5, false), 4) << "towards b";
  EXPECT_EQ(build(s, 5).next_waypoint(0, 5, false), 4) << "D is taken before the cap is tested";
}

TEST(WaypointGraphSearch, EstimateIsTheStraightLineToTheDestination) {
  // A 2 x 2 square, 0 (0,0), 1 (10,0), 2 (0,10), 3 (10,10), and D = 4 at (20, 0), reached from 1 (10) and from
  // 3 (hypot(10, 10)). From 0: 1 has total 10 + 10 = 20, 2 has 10 + hypot(20, 10) = 32.4; 1 reaches D first.
  auto s = spec(5, {{0, 1, 10}, {0, 2, 10}, {1, 4, 10}, {2, 3, 10}, {3, 4, 14.142135623730951}});
  s.positions << 0, 0, 10, 0, 0, 10, 10, 10, 20, 0;
  auto g = build(s);
  EXPECT_EQ(g.next_waypoint(0, 4, false), 1);
  // One robot on 1 makes its total 60 > 32.4: 2 is expanded (opens 3 at 20 + hypot(10, 10) = 34.1), then 3
  // (opens D at 34.1), then D (34.1 < 60).
  g.add_robot(1);
  EXPECT_EQ(g.next_waypoint(0, 4, false), 2);
}

TEST(WaypointGraphSearch, SearchesAreIndependent) {
  // Scratch state is reused: a search after others gives the answer a fresh graph gives.
  const auto s = spec(4, {{0, 1, 1}, {1, 3, 1}, {0, 2, 30}, {2, 3, 5}, {3, 0, 1}});
  auto g = build(s);
  for (int k = 0; k < 5; ++k) {
    EXPECT_EQ(g.next_waypoint(0, 3, false), 1);
    EXPECT_EQ(g.next_waypoint(3, 2, false), 0);
    EXPECT_EQ(g.next_waypoint(1, 2, false), 3);
  }
}

// ------------------------------------------------------------------ tie priority

TEST(WaypointGraphTies, PriorityIsASeededPermutation) {
  const auto s = spec(50, {});
  const auto a = build(s, 1000, 7).tie_priority();
  EXPECT_EQ(build(s, 1000, 7).tie_priority(), a) << "one seed, one priority";
  EXPECT_NE(build(s, 1000, 8).tie_priority(), a);
  auto sorted = a;
  std::sort(sorted.begin(), sorted.end());
  for (int k = 0; k < 50; ++k) EXPECT_EQ(sorted[static_cast<std::size_t>(k)], k);
}

TEST(WaypointGraphTies, EqualTotalsGoToTheLowerPriority) {
  // S=0 -> a=1 -> D=3 and S -> b=2 -> D, all weights 1: a tie at every level.
  const auto s = spec(4, {{0, 1, 1}, {0, 2, 1}, {1, 3, 1}, {2, 3, 1}});
  int chose_a = 0;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    auto g = build(s, 1000, seed);
    const int expected = g.tie_priority()[1] < g.tie_priority()[2] ? 1 : 2;
    EXPECT_EQ(g.next_waypoint(0, 3, false), expected) << "seed " << seed;
    chose_a += expected == 1;
  }
  EXPECT_GT(chose_a, 0);
  EXPECT_LT(chose_a, 20);
}

// ------------------------------------------------------------------ counts and nearest

TEST(WaypointGraphCounts, AddRemoveSetClear) {
  auto g = build(spec(3, {}));
  g.add_robot(1);
  g.add_robot(1);
  g.add_robot(2);
  g.remove_robot(1);
  EXPECT_EQ(g.robot_counts(), (std::vector<std::int32_t>{0, 1, 1}));
  g.set_robot_count(0, 4);
  EXPECT_EQ(g.robot_counts(), (std::vector<std::int32_t>{4, 1, 1}));
  g.clear_robot_counts();
  EXPECT_EQ(g.robot_counts(), (std::vector<std::int32_t>{0, 0, 0}));
  EXPECT_THROW(g.remove_robot(0), std::invalid_argument);
  EXPECT_THROW(g.set_robot_count(0, -1), std::invalid_argument);
  EXPECT_THROW(g.add_robot(3), std::invalid_argument);
  EXPECT_THROW(g.add_robot(-1), std::invalid_argument);
  EXPECT_EQ(g.robot_counts(), (std::vector<std::int32_t>{0, 0, 0})) << "a refused change changes nothing";
}

TEST(WaypointGraphNearest, FirstStrictlyNearerInWaypointOrder) {
  auto s = spec(4, {});
  s.positions << 0, 0, 10, 0, 0, 10, 10, 10;
  const auto g = build(s);
  EXPECT_EQ(g.nearest(1, 2), 0);
  EXPECT_EQ(g.nearest(9, 9.5), 3);
  EXPECT_EQ(g.nearest(5, 5), 0) << "all four tie: the first";
  EXPECT_EQ(g.nearest(10, 5), 1) << "1 and 3 tie: the first";
  EXPECT_EQ(g.nearest(-100, 1e6), 2);
  EXPECT_THROW(g.nearest(std::nan(""), 0), std::invalid_argument);
}

// The cell index must answer exactly as the scan: on a lattice with many exact ties, near and far from it,
// on points that round differently, with coincident waypoints, one waypoint, and one row.
TEST(WaypointGraphNearest, CellsAnswerAsTheScan) {
  std::uint64_t state = 12345;
  auto uniform = [&](double lo, double hi) {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return lo + (hi - lo) * static_cast<double>(state >> 11) * 0x1.0p-53;
  };
  std::vector<Centres> layouts;
  Centres lattice(21 * 14, 2);
  for (int k = 0; k < lattice.rows(); ++k) lattice.row(k) << 5.0 + 10.0 * (k % 21), 7.5 + 20.0 * (k / 21);
  layouts.push_back(lattice);
  Centres scattered(300, 2);
  for (int k = 0; k < scattered.rows(); ++k) scattered.row(k) << uniform(0, 200), uniform(0, 300);
  scattered.row(7) = scattered.row(3);  // coincident: the lower index wins
  layouts.push_back(scattered);
  layouts.push_back(Centres::Constant(1, 2, 4.0));
  Centres row(50, 2);
  for (int k = 0; k < row.rows(); ++k) row.row(k) << 3.0 * k, 1.0;
  layouts.push_back(row);
  for (const Centres& positions : layouts) {
    const auto g = build(test::compressed_rows(positions, {}, {}));
    for (int k = 0; k < 4000; ++k) {
      const double x = k % 4 == 0 ? std::round(uniform(-20, 230)) : uniform(-300, 500);
      const double y = k % 4 == 0 ? std::round(uniform(-20, 330)) * 0.5 : uniform(-300, 600);
      ASSERT_EQ(g.nearest(x, y), g.nearest_by_scan(x, y)) << "at (" << x << ", " << y << ")";
    }
    for (Eigen::Index w = 0; w < positions.rows(); ++w)
      ASSERT_EQ(g.nearest(positions(w, 0), positions(w, 1)), g.nearest_by_scan(positions(w, 0), positions(w, 1)));
    EXPECT_EQ(g.nearest(-1e7, 3e8), g.nearest_by_scan(-1e7, 3e8));
  }
}

// ------------------------------------------------------------------ validation

TEST(WaypointGraphValidation, BadIndicesInQueries) {
  auto g = build(spec(2, {{0, 1, 1}}));
  EXPECT_THROW(g.next_waypoint(2, 0, false), std::invalid_argument);
  EXPECT_THROW(g.next_waypoint(0, -1, false), std::invalid_argument);
  EXPECT_THROW(static_cast<void>(g.is_storage(5)), std::invalid_argument);
}

TEST(WaypointGraphValidation, RefusesBadArrays) {
  const auto good = spec(3, {{0, 1, 1}, {1, 2, 2}, {2, 0, 3}}, {1});
  EXPECT_NO_THROW(build(good));

  auto s = spec(0, {});
  expect_invalid(s, "positions");
  s = good;
  s.positions(1, 0) = std::nan("");
  expect_invalid(s, "positions must be finite");
  s = good;
  s.positions(2, 1) = 1e300;
  expect_invalid(s, "single precision");
  s = good;
  s.offsets.pop_back();
  expect_invalid(s, "out_offsets must have one entry per waypoint plus one (4), got 3");
  s = good;
  s.offsets[0] = 1;
  expect_invalid(s, "out_offsets[0] must be 0");
  s = good;
  s.offsets = {0, 2, 1, 3};
  expect_invalid(s, "out_offsets must be non-decreasing");
  s = good;
  s.offsets.back() = 2;
  expect_invalid(s, "out_offsets[-1] must equal the number of edges (3)");
  s = good;
  s.weights.pop_back();
  expect_invalid(s, "edge_target and edge_weight must have the same length");
  s = good;
  s.targets[1] = 3;
  expect_invalid(s, "edge_target[1] = 3 is not a waypoint index in [0, 3)");
  s = good;
  s.targets[1] = -1;
  expect_invalid(s, "edge_target[1] = -1");
  s = good;
  s.targets[1] = 1;
  expect_invalid(s, "self-loop at waypoint 1");
  s = spec(3, {{0, 1, 1}, {0, 1, 2}});
  expect_invalid(s, "waypoint 0 has two edges to waypoint 1");
  s = good;
  s.weights[2] = -0.5;
  expect_invalid(s, "edge_weight[2] must be finite and >= 0");
  s = good;
  s.weights[0] = std::nan("");
  expect_invalid(s, "edge_weight[0]");
  s = good;
  s.storage.push_back(0);
  expect_invalid(s, "is_storage must have one entry per waypoint (3), got 4");
  expect_invalid(good, "crowding_penalty must be finite and >= 0", -1.0);
  expect_invalid(good, "crowding_penalty", std::nan(""));
  expect_invalid(good, "max_expansions must be >= 0", 40.0, -1);
}

}  // namespace
}  // namespace ei
