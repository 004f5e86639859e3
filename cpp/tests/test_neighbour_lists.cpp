// NeighbourLists against brute force: every robot within the core reach of another is on its list at every
// step, however the robots move within the speed limit, and the stored-bucket queries see exactly the
// stored buckets a full scan sees.
#include "fleet_scene.hpp"
#include "neighbour_lists.hpp"

#include <gtest/gtest.h>

#include <random>
#include <set>

namespace ei {
namespace {

using test::kRadius;

struct Scene {
  Centres robots, buckets;
  Eigen::VectorXd robot_radii, bucket_radii;
  IndexVector carrying, bucket_carrier;
  FleetDiscs discs() const { return {robots, robot_radii, buckets, bucket_radii, carrying, bucket_carrier}; }
};

Scene random_scene(int robots, int buckets, const MapRect& map, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> x(kRadius, map.width - kRadius), y(kRadius, map.height - kRadius);
  Scene s;
  s.robots.resize(robots, 2);
  s.buckets.resize(buckets, 2);
  for (int i = 0; i < robots; ++i) s.robots.row(i) << x(rng), y(rng);
  for (int b = 0; b < buckets; ++b) s.buckets.row(b) << x(rng), y(rng);
  s.robot_radii = Eigen::VectorXd::Constant(robots, kRadius);
  s.bucket_radii = Eigen::VectorXd::Constant(buckets, kRadius);
  s.carrying = IndexVector::Constant(robots, -1);
  s.bucket_carrier = IndexVector::Constant(buckets, -1);
  return s;
}

QueryReach reference_reach() {
  QueryReach r;
  r.lookahead = 12.0;
  r.evade_radius = 16.0;
  r.max_speed = 50.0;
  r.max_robot_radius = kRadius;
  r.max_bucket_radius = kRadius;
  return r;
}

std::set<int> listed(const NeighbourLists& lists, int robot) {
  std::set<int> out;
  lists.any_near(robot, [&](std::int32_t j) {
    out.insert(j);
    return false;
  });
  return out;
}

void expect_lists_cover_core_reach(const NeighbourLists& lists, const Scene& s, int step) {
  const double reach = lists.core_reach();
  for (int i = 0; i < s.robots.rows(); ++i) {
    const std::set<int> mine = listed(lists, i);
    EXPECT_EQ(mine.count(i), 0u) << "robot " << i << " lists itself";
    for (int j = 0; j < s.robots.rows(); ++j) {
      if (j == i || (row_of(s.robots, i) - row_of(s.robots, j)).norm() > reach) continue;
      EXPECT_EQ(mine.count(j), 1u) << "step " << step << ": robot " << j << " within " << reach << " of " << i;
    }
  }
}

TEST(NeighbourLists, EveryRobotWithinTheCoreReachIsListedAtEveryStep) {
  for (const int robots : {12, 150}) {  // the all-pairs build and the grid sweep
    const MapRect map{300.0, 200.0};
    std::mt19937_64 rng(7 + static_cast<unsigned>(robots));
    Scene s = random_scene(robots, 0, map, rng);
    const double dt = 1.0 / 60.0;
    NeighbourLists lists(map, reference_reach(), robots, dt);
    std::uniform_real_distribution<double> angle(-M_PI, M_PI);
    for (int step = 0; step < 40; ++step) {
      lists.open_step(dt);
      // Every robot moves at full speed in a random direction, the worst case the skin must absorb.
      for (int i = 0; i < robots; ++i) {
        const double a = angle(rng);
        Vec2 p = row_of(s.robots, i) + 50.0 * dt * Vec2(std::cos(a), std::sin(a));
        p = p.cwiseMax(Vec2::Constant(kRadius)).cwiseMin(Vec2(map.width - kRadius, map.height - kRadius));
        set_row(s.robots, i, p);
      }
      if (lists.stale()) lists.rebuild(s.discs(), dt);
      expect_lists_cover_core_reach(lists, s, step);
    }
  }
}

TEST(NeighbourLists, TouchBandHoldsEveryRobotThatCanTouchAfterThisStep) {
  const MapRect map{200.0, 200.0};
  std::mt19937_64 rng(3);
  Scene s = random_scene(200, 0, map, rng);
  const double dt = 1.0 / 60.0;
  NeighbourLists lists(map, reference_reach(), 200, dt);
  lists.open_step(dt);
  if (lists.stale()) lists.rebuild(s.discs(), dt);
  // Two robots of radius 4 can touch after one move of at most 50 / 60 each.
  const double touching = 2.0 * kRadius + 2.0 * 50.0 * dt;
  for (int i = 0; i < 200; ++i) {
    std::set<int> touch;
    lists.any_near(
        i,
        [&](std::int32_t j) {
          touch.insert(j);
          return false;
        },
        NeighbourLists::kTouchBand);
    for (int j = 0; j < 200; ++j)
      if (j != i && (row_of(s.robots, i) - row_of(s.robots, j)).norm() <= touching) {
        EXPECT_EQ(touch.count(j), 1u);
      }
  }
}

TEST(NeighbourLists, StoredBucketQueriesSeeWhatAFullScanSees) {
  const MapRect map{300.0, 300.0};
  std::mt19937_64 rng(11);
  Scene s = random_scene(30, 400, map, rng);
  const double dt = 1.0 / 60.0;
  NeighbourLists lists(map, reference_reach(), 30, dt);
  if (lists.stale()) lists.rebuild(s.discs(), dt);
  // Robot 0 picks up bucket 5 (the grid was built with it stored), robot 1 sets bucket 9 down elsewhere.
  s.carrying[0] = 5;
  s.bucket_carrier[5] = 0;
  s.buckets.row(9) << 150.0, 150.0;
  lists.bucket_set_down(9);
  std::uniform_real_distribution<double> x(0.0, 300.0);
  for (int q = 0; q < 200; ++q) {
    const Vec2 p(x(rng), x(rng));
    const double reach = 20.0;
    std::set<int> seen, expected;
    lists.any_stored_bucket(p, reach, s.bucket_carrier, [&](std::int32_t k) {
      if ((row_of(s.buckets, k) - p).norm() <= reach) seen.insert(k);
      return false;
    });
    for (int k = 0; k < 400; ++k) {
      if (s.bucket_carrier[k] < 0 && (row_of(s.buckets, k) - p).norm() <= reach) expected.insert(k);
    }
    EXPECT_EQ(seen, expected) << "query " << q;
  }
  // A carrier's own list covers every stored bucket within bucket_reach() of it.
  std::set<int> listed_buckets, expected;
  lists.bucket_list_of(0, s.discs());
  lists.any_listed_bucket(0, s.bucket_carrier, [&](std::int32_t k) {
    listed_buckets.insert(k);
    return false;
  });
  for (int k = 0; k < 400; ++k)
    if (s.bucket_carrier[k] < 0 && (row_of(s.buckets, k) - row_of(s.robots, 0)).norm() <= lists.bucket_reach())
      expected.insert(k);
  for (const int k : expected) EXPECT_EQ(listed_buckets.count(k), 1u) << "bucket " << k;
}

// A map far larger than the grids' cell limit at the natural cell size still gets a (coarser) grid.
TEST(NeighbourLists, AHugeMapIsServedByWiderCells) {
  FleetParams params;
  params.map = MapRect{1e7, 1e7};
  Fleet f = test::make_fleet(params, {{100.0, 100.0}, {5e6, 5e6}});
  f.move_to(0, Vec2(300.0, 100.0));
  std::optional<Event> event;
  while (!event && f.time() < 30.0) event = f.advance(f.time() + 1.0);
  ASSERT_TRUE(event.has_value());
  EXPECT_EQ(event->kind, EventKind::kArrived);
  EXPECT_LT((test::pos(f, 0) - Vec2(300.0, 100.0)).norm(), 2.5 / 3.0);
  EXPECT_TRUE(f.is_position_free(1, Vec2(5e6 + 10.0, 5e6)));
}

}  // namespace
}  // namespace ei
