// Fleet stepper tests over long random runs: invariants after every step, the neighbour-list queries against
// a scan of every disc, and determinism per seed.
#include "fleet.hpp"
#include "fleet_scene.hpp"
#include "random.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <vector>

namespace ei {
namespace {

using test::bit;
using test::count_events;
using test::kDt;
using test::kInf;
using test::kRadius;
using test::make_fleet;
using test::pos;
using test::vel;

// ------------------------------------------------------------------ random runs

struct Scene {
  std::vector<Vec2> robots, buckets;
};

// Non-overlapping random discs: rejection sampling against everything placed so far.
std::vector<Vec2> place_apart(std::mt19937_64& rng, int count, double w, double h, double spacing,
                              const std::vector<Vec2>& existing = {}) {
  std::uniform_real_distribution<double> ux(kRadius, w - kRadius), uy(kRadius, h - kRadius);
  std::vector<Vec2> all = existing, out;
  while (static_cast<int>(out.size()) < count) {
    const Vec2 p(ux(rng), uy(rng));
    bool ok = true;
    for (const auto& q : all) ok = ok && (p - q).norm() > spacing;
    if (ok) {
      out.push_back(p);
      all.push_back(p);
    }
  }
  return out;
}

// Robots 0..carriers-1 start on buckets 0..carriers-1 and carry them.
Scene random_scene(std::uint64_t seed, int robots, int buckets, int carriers, double w, double h) {
  std::mt19937_64 rng(seed);
  Scene s;
  s.buckets = place_apart(rng, buckets, w, h, 2.0 * kRadius + 0.5);
  s.robots.assign(s.buckets.begin(), s.buckets.begin() + carriers);
  const auto rest = place_apart(rng, robots - carriers, w, h, 2.0 * kRadius + 0.5, s.robots);
  s.robots.insert(s.robots.end(), rest.begin(), rest.end());
  return s;
}

// Re-issues a random command on every ARRIVED/COMMAND_DONE: mostly move_to, sometimes drive or hold.
void reissue(Fleet& f, int robot, std::mt19937_64& rng, double w, double h) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double r = u(rng);
  if (r < 0.85) {
    f.move_to(robot, Vec2(kRadius + (w - 2 * kRadius) * u(rng), kRadius + (h - 2 * kRadius) * u(rng)));
  } else if (r < 0.95) {
    f.drive(robot, 2.0 * M_PI * u(rng), 50.0 * u(rng), 1.5 * u(rng));
  } else {
    f.hold(robot, 0.5 * u(rng));
  }
}

TEST(FleetRandomRun, InvariantsHoldAfterEveryStep) {
  const double w = 200.0, h = 300.0;
  const int n = 60, m = 68, carriers = 15;
  const Scene s = random_scene(7, n, m, carriers, w, h);
  FleetParams params;
  params.seed = 99;
  params.stop_mask = bit(EventKind::kArrived) | bit(EventKind::kCommandDone) | bit(EventKind::kCollided);
  Fleet f = make_fleet(params, s.robots, s.buckets);
  for (int i = 0; i < carriers; ++i) ASSERT_TRUE(f.pickup(i, i, 2.5));
  f.set_reflex(-1, EventKind::kConflict, Reflex{ReflexKind::kEvade, 0.25});
  f.set_reflex(-1, EventKind::kBlocked, Reflex{ReflexKind::kEvade, 0.0});
  std::mt19937_64 rng(3);
  for (int i = 0; i < n; ++i) reissue(f, i, rng, w, h);

  std::vector<Event> all_events;
  Centres last_pos = f.positions(), last_vel = f.velocities();
  Centres offsets(n, 2);
  for (int i = 0; i < carriers; ++i) offsets.row(i) = f.bucket_positions().row(i) - f.positions().row(i);
  const Centres stored_start = f.bucket_positions();
  const double a_dt = params.max_accel * params.dt;
  const int steps = 4000;
  long collided_steps = 0, moving_steps = 0;
  for (int step = 0; step < steps; ++step) {
    const double until = f.time() + params.dt;
    const Eigen::VectorXd frozen_before = f.frozen_until();
    const double step_start = f.time();
    std::vector<bool> collided(n, false);
    while (const auto event = f.advance(until)) {
      if (event->kind == EventKind::kCollided) {
        collided[static_cast<std::size_t>(event->robot)] = true;
      } else {
        reissue(f, event->robot, rng, w, h);
      }
    }
    auto log = f.drain_log();
    all_events.insert(all_events.end(), log.begin(), log.end());
    ASSERT_EQ(f.steps_taken(), static_cast<std::uint64_t>(step + 1));

    for (int i = 0; i < n; ++i) {
      const Vec2 p = pos(f, i), v = vel(f, i);
      ASSERT_TRUE(disc_inside_map(p, kRadius, params.map)) << "robot " << i << " step " << step;
      ASSERT_LE(v.norm(), params.max_speed + 1e-9);
      const Vec2 dv = v - last_vel.row(i).transpose();
      const Vec2 dp = p - last_pos.row(i).transpose();
      if (frozen_before[i] > step_start + 1e-9) {
        ASSERT_EQ(dp.norm(), 0.0) << "frozen robot " << i << " moved at step " << step;
      } else if (collided[static_cast<std::size_t>(i)]) {
        ++collided_steps;
        ASSERT_EQ(dp.norm(), 0.0);
        ASSERT_EQ(v.norm(), 0.0);
      } else {
        ASSERT_LE(dv.norm(), a_dt + 1e-9) << "robot " << i << " step " << step;
        ASSERT_LE((dp - v * params.dt).norm(), 1e-9);  // explicit Euler with the new velocity
        if (v.norm() > 0.0) ++moving_steps;
      }
      for (int j = i + 1; j < n; ++j) {
        ASSERT_GT((p - pos(f, j)).squaredNorm(), 4.0 * kRadius * kRadius) << i << " overlaps " << j;
      }
    }
    for (int b = 0; b < m; ++b) {
      const int carrier = f.bucket_carriers()[b];
      const Vec2 bp = f.bucket_positions().row(b).transpose();
      if (carrier < 0) {
        ASSERT_EQ(bp, Vec2(stored_start.row(b).transpose()));
        continue;
      }
      ASSERT_LE((bp - pos(f, carrier) - offsets.row(carrier).transpose()).norm(), 1e-9);
      for (int k = 0; k < m; ++k) {
        if (k == b) continue;
        ASSERT_GT((bp - Vec2(f.bucket_positions().row(k).transpose())).squaredNorm(), 4.0 * kRadius * kRadius)
            << "carried bucket " << b << " overlaps bucket " << k << " at step " << step;
      }
    }
    last_pos = f.positions();
    last_vel = f.velocities();
  }
  // Collision counters equal the logged COLLIDED events, cause by cause and robot by robot.
  Fleet::Counts from_log = Fleet::Counts::Zero(n, 3);
  for (const auto& e : all_events) {
    if (e.kind != EventKind::kCollided) continue;
    const int cause = e.other_kind == ObjectKind::kRobot ? 0 : e.other_kind == ObjectKind::kBucket ? 1 : 2;
    ASSERT_NE(e.other_kind, ObjectKind::kNone);
    ++from_log(e.robot, cause);
  }
  EXPECT_EQ(from_log, f.collisions());
  EXPECT_EQ(collided_steps, f.collisions().sum());
  // The scene must actually be busy for the invariants to mean something.
  EXPECT_GT(moving_steps, static_cast<long>(steps) * n / 4);
  EXPECT_GT(count_events(all_events, EventKind::kConflict), 100);
  EXPECT_GT(count_events(all_events, EventKind::kArrived), 50);
}

// A robot's own queries read neighbour lists rebuilt every few steps (stored in distance bands) and, when it
// carries, its list of stored buckets; queries at other places read grids filed at the rebuilds. A scan of
// every disc must give the same answers at every step, for a fleet that builds its lists from all pairs
// (12 robots on a quarter of the reference map, rebuilt every 8 steps) and one that sweeps the grid (60 on
// the reference map, every 4 steps).
bool free_by_scan(const Fleet& f, int robot, const Vec2& p) {
  const MapRect map = f.params().map;
  if (!disc_inside_map(p, f.robot_radii()[robot], map)) return false;
  for (int j = 0; j < f.robot_count(); ++j) {
    if (j != robot && discs_overlap(p, f.robot_radii()[robot], pos(f, j), f.robot_radii()[j])) return false;
  }
  const int own = f.carrying()[robot];
  if (own < 0) return true;
  const Vec2 c = p + (f.bucket_positions().row(own) - f.positions().row(robot)).transpose();
  if (!disc_inside_map(c, f.bucket_radii()[own], map)) return false;
  for (int k = 0; k < f.bucket_count(); ++k) {
    if (k != own && discs_overlap(c, f.bucket_radii()[own], f.bucket_positions().row(k).transpose(), f.bucket_radii()[k]))
      return false;
  }
  return true;
}

class FleetListQueries : public ::testing::TestWithParam<int> {};

TEST_P(FleetListQueries, AgreeWithAScanOfEveryDiscAtEveryStep) {
  const int n = GetParam(), m = 68, carriers = n / 2;
  const double w = n < 20 ? 100.0 : 200.0, h = n < 20 ? 150.0 : 300.0;
  const Scene s = random_scene(17, n, m, carriers, w, h);
  FleetParams params;
  params.map = MapRect{w, h};
  params.seed = 23;
  params.stop_mask = bit(EventKind::kArrived) | bit(EventKind::kCommandDone);
  Fleet f = make_fleet(params, s.robots, s.buckets);
  for (int i = 0; i < carriers; ++i) ASSERT_TRUE(f.pickup(i, i, 2.5));
  f.set_reflex(-1, EventKind::kConflict, Reflex{ReflexKind::kEvade, 0.25});
  f.set_reflex(-1, EventKind::kBlocked, Reflex{ReflexKind::kEvade, 0.0});
  std::mt19937_64 rng(29);
  std::uniform_real_distribution<double> offset(-12.0, 12.0);
  for (int i = 0; i < n; ++i) reissue(f, i, rng, w, h);
  const InteractionMask mask{params.robot_interaction, params.bucket_interaction};
  int seen = 0, blocked_spots = 0, setdowns = 0;
  for (int step = 0; step < 1500; ++step) {
    while (const auto event = f.advance(f.time() + params.dt)) reissue(f, event->robot, rng, w, h);
    // Now and then a carrier at rest sets its bucket down, so the stored-bucket grid gains a bucket between
    // its refilings and every carrier's list is remade while the run goes on.
    if (step % 300 == 150) {
      for (int i = 0; i < n; ++i) {
        if (f.carrying()[i] >= 0 && f.setdown(i)) {
          ++setdowns;
          break;
        }
      }
    }
    const ei::Scene scene{f.positions(), f.robot_radii(), f.bucket_positions(), f.bucket_radii(), params.map};
    for (int i = 0; i < n; ++i) {
      const Obstacle want = nearest_in_cone(scene, i, f.headings()[i], f.carrying()[i], params.cone, mask);
      const Obstacle got = f.cone_obstacle_of(i);
      ASSERT_EQ(got.kind, want.kind) << "robot " << i << " step " << step;
      ASSERT_EQ(got.index, want.index) << "robot " << i << " step " << step;
      ASSERT_EQ(got.distance, want.distance) << "robot " << i << " step " << step;
      if (got.kind != ObjectKind::kNone) ++seen;
      const Vec2 spot = pos(f, i) + Vec2(offset(rng), offset(rng));
      const bool free = free_by_scan(f, i, spot);
      ASSERT_EQ(f.is_position_free(i, spot), free) << "robot " << i << " step " << step;
      if (!free) ++blocked_spots;
    }
  }
  // The checks must have met obstacles and occupied spots for the agreement to mean something.
  EXPECT_GT(seen, 200);
  EXPECT_GT(blocked_spots, 1000);
  EXPECT_GE(setdowns, 3);
}

INSTANTIATE_TEST_SUITE_P(AllPairsAndGridSweep, FleetListQueries, ::testing::Values(12, 60));

std::vector<Centres> trajectory(std::uint64_t seed, int steps) {
  const Scene s = random_scene(11, 40, 20, 0, 80.0, 120.0);
  FleetParams params;
  params.map = MapRect{80.0, 120.0};
  params.seed = seed;
  Fleet f = make_fleet(params, s.robots, s.buckets);
  f.set_reflex(-1, EventKind::kConflict, Reflex{ReflexKind::kEvade, 0.25});
  f.set_reflex(-1, EventKind::kBlocked, Reflex{ReflexKind::kEvade, 0.0});
  std::mt19937_64 rng(5);
  for (int i = 0; i < f.robot_count(); ++i) reissue(f, i, rng, 80.0, 120.0);
  std::vector<Centres> out;
  for (int step = 0; step < steps; ++step) {
    while (const auto event = f.advance(f.time() + params.dt)) reissue(f, event->robot, rng, 80.0, 120.0);
    out.push_back(f.positions());
  }
  return out;
}

TEST(FleetRandomRun, SameSeedSameTrajectoryDifferentSeedDiffers) {
  const auto a = trajectory(1, 600), b = trajectory(1, 600), c = trajectory(2, 600);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) ASSERT_EQ(a[k], b[k]) << "step " << k;
  EXPECT_NE(a.back(), c.back());
}

}  // namespace
}  // namespace ei
