// Fleet stepper tests: hand-computed kinematics and event timing, the collision rules of reference
// section 4, move/evade behaviour of sections 7 and 9 (long random runs: test_fleet_random_runs.cpp).
//
// Kinematics with the reference constants (dt = 1/60 s, a = 100, vmax = 50). Each step a robot first
// moves with the target velocity its last act set, then acts at the step's end (reference section 3): a
// command given before the first step acts at the end of step 1 (the robot has not moved: its target was
// still 0), and motion starts in step 2. From rest, move k (made in step k + 1) is at speed
// min(50, a dt k) = min(50, 5k/3), and explicit Euler puts the robot a dt^2 k(k+1)/2 = k(k+1)/72 map units
// further after k moves while it accelerates; after step s a robot that was commanded at rest before step 1
// has made s - 1 moves.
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

// Distance covered in k Euler moves from rest while still accelerating (k <= 30).
double accel_distance(int k) { return k * (k + 1) / 72.0; }

// ------------------------------------------------------------------ kinematics

TEST(FleetKinematics, DriveFromRestFollowsTheEulerSum) {
  Fleet f = make_fleet(FleetParams{}, {{20.0, 150.0}});
  f.drive(0, 0.0, 50.0, 10.0);
  // Step 1: no move (the target is still 0); the drive acts at its end and sets the target to 50.
  ASSERT_FALSE(f.advance(kDt).has_value());
  EXPECT_NEAR(f.time(), kDt, 1e-12);
  EXPECT_EQ(pos(f, 0), Vec2(20.0, 150.0));
  EXPECT_EQ(vel(f, 0).norm(), 0.0);
  EXPECT_EQ(f.target_speeds()[0], 50.0);
  // Step k (k >= 2) makes move k - 1, at speed min(50, 5(k - 1)/3).
  double x = 20.0;
  for (int k = 2; k <= 61; ++k) {
    ASSERT_FALSE(f.advance(k * kDt).has_value());
    const double v = std::min(50.0, 100.0 * kDt * (k - 1));
    x += v * kDt;
    EXPECT_NEAR(f.time(), k * kDt, 1e-12);
    EXPECT_NEAR(vel(f, 0).x(), v, 1e-9) << "step " << k;
    EXPECT_EQ(vel(f, 0).y(), 0.0);
    EXPECT_NEAR(pos(f, 0).x(), x, 1e-9) << "step " << k;
    EXPECT_EQ(pos(f, 0).y(), 150.0);
    if (k == 30) {
      EXPECT_LT(vel(f, 0).x(), 50.0 - 1.0);  // move 29: 145/3
    }
    if (k == 31) {
      // Move 30 reaches full speed, 0.5 s after the drive acted; Euler covers the continuous 12.5 plus half
      // a step at full speed.
      EXPECT_NEAR(vel(f, 0).x(), 50.0, 1e-9);
      EXPECT_NEAR(pos(f, 0).x() - 20.0, 465.0 / 36.0, 1e-9);
      EXPECT_NEAR(pos(f, 0).x() - 20.0, 12.5 + 0.5 * 50.0 * kDt, 1e-9);
    }
  }
  // 60 moves: 30 accelerating, then 30 at full speed (25 map units).
  EXPECT_NEAR(pos(f, 0).x(), 20.0 + 465.0 / 36.0 + 25.0, 1e-9);
  EXPECT_NEAR(f.distance_travelled()[0], 465.0 / 36.0 + 25.0, 1e-9);
  EXPECT_EQ(f.steps_taken(), 61u);
}

TEST(FleetKinematics, DriveAlongADiagonalIsRateLimitedAsAVector) {
  Fleet f = make_fleet(FleetParams{}, {{50.0, 50.0}});
  const double heading = M_PI / 4.0;
  f.drive(0, heading, 50.0, 10.0);
  ASSERT_FALSE(f.advance(1 * kDt).has_value());
  EXPECT_EQ(vel(f, 0).norm(), 0.0);  // the drive acted at the end of step 1
  ASSERT_FALSE(f.advance(2 * kDt).has_value());
  // |dv| <= a dt applies to the vector, not per component.
  EXPECT_NEAR(vel(f, 0).norm(), 100.0 * kDt, 1e-9);
  EXPECT_NEAR(vel(f, 0).x(), vel(f, 0).y(), 1e-12);
  // Full speed after 30 moves, made in steps 2..31.
  ASSERT_FALSE(f.advance(31 * kDt).has_value());
  EXPECT_NEAR(vel(f, 0).norm(), 50.0, 1e-9);
}

TEST(FleetKinematics, DriveCommandDoneAtItsDurationThenBrakesToRest) {
  Fleet f = make_fleet(FleetParams{}, {{20.0, 150.0}});
  f.drive(0, 0.0, 50.0, 0.5);
  const auto event = f.advance(10.0);
  ASSERT_TRUE(event.has_value());
  EXPECT_EQ(event->kind, EventKind::kCommandDone);
  EXPECT_EQ(event->robot, 0);
  // The first act at or after 0.5 s: the end of step 30, after 29 moves (steps 2..30).
  EXPECT_NEAR(event->time, 0.5, 1e-12);
  EXPECT_EQ(f.task_kinds()[0], static_cast<std::int8_t>(TaskKind::kIdle));
  EXPECT_EQ(f.target_speeds()[0], 0.0);
  EXPECT_NEAR(vel(f, 0).x(), 29.0 * 5.0 / 3.0, 1e-9);
  EXPECT_NEAR(pos(f, 0).x(), 20.0 + accel_distance(29), 1e-9);  // 870/72 = 435/36
  // Braking from 145/3 at 5/3 per step: 28 moves at 5k/3, k = 28..1, adding 406/36 map units; the 29th
  // reaches speed 0 exactly and does not move.
  EXPECT_FALSE(f.advance(10.0).has_value());
  EXPECT_EQ(vel(f, 0).norm(), 0.0);
  EXPECT_NEAR(pos(f, 0).x(), 20.0 + 435.0 / 36.0 + 406.0 / 36.0, 1e-9);
  EXPECT_EQ(count_events(f.drain_log(), EventKind::kCommandDone), 1);
}

TEST(FleetKinematics, HoldCommandDoneTimingAndTheNextCommandActsAtOnce) {
  Fleet f = make_fleet(FleetParams{}, {{20.0, 150.0}});
  f.hold(0, 0.25);
  auto event = f.advance(10.0);
  ASSERT_TRUE(event.has_value());
  EXPECT_EQ(event->kind, EventKind::kCommandDone);
  EXPECT_NEAR(event->time, 0.25, 1e-12);  // the act at the end of step 15
  EXPECT_EQ(pos(f, 0), Vec2(20.0, 150.0));
  // A command installed while suspended on the robot's own event acts at once, at the end of step 15: its
  // duration counts from 0.25 s, and moves start in step 16. The act at the end of step 45 (0.75 s) ends
  // it, after 30 moves (steps 16..45), the last of which reached full speed.
  f.drive(0, 0.0, 50.0, 0.5);
  EXPECT_EQ(f.target_speeds()[0], 0.0);
  event = f.advance(10.0);
  ASSERT_TRUE(event.has_value());
  EXPECT_EQ(event->kind, EventKind::kCommandDone);
  EXPECT_NEAR(event->time, 0.75, 1e-12);
  EXPECT_NEAR(vel(f, 0).x(), 50.0, 1e-9);
  EXPECT_NEAR(pos(f, 0).x(), 20.0 + accel_distance(30), 1e-9);

  // A command given before the first step acts at the end of that step: a zero hold is done at dt.
  Fleet g = make_fleet(FleetParams{}, {{20.0, 150.0}});
  g.hold(0, 0.0);
  event = g.advance(1.0);
  ASSERT_TRUE(event.has_value());
  EXPECT_NEAR(event->time, kDt, 1e-12);
  EXPECT_EQ(g.steps_taken(), 0u);  // the step is suspended at robot 0's act
  g.hold(0, kInf);
  EXPECT_FALSE(g.advance(5.0).has_value());
  EXPECT_EQ(g.task_kinds()[0], static_cast<std::int8_t>(TaskKind::kHold));
}

TEST(FleetMoveTo, ReachesAGoalInOpenSpaceAndArrivesAtRest) {
  const Vec2 start(40.0, 60.0), goal(150.0, 240.0);
  const double straight = (goal - start).norm() / 50.0;
  for (const bool quirk : {false, true}) {
    FleetParams params;
    params.cruise_estimate_quirk = quirk;
    Fleet f = make_fleet(params, {start});
    f.move_to(0, goal);
    double farthest_past = 0.0;  // how far beyond the goal (along the travel direction) the robot got
    std::optional<Event> event;
    while (!event && f.time() < 120.0) {
      event = f.advance(f.time() + kDt);
      farthest_past = std::max(farthest_past, (pos(f, 0) - goal).dot((goal - start).normalized()));
    }
    ASSERT_TRUE(event.has_value());
    EXPECT_EQ(event->kind, EventKind::kArrived);
    EXPECT_EQ(event->robot, 0);
    EXPECT_LT((pos(f, 0) - goal).norm(), 2.5 / 3.0);
    EXPECT_EQ(vel(f, 0).norm(), 0.0);
    EXPECT_EQ(f.task_kinds()[0], static_cast<std::int8_t>(TaskKind::kIdle));
    EXPECT_EQ(f.collisions().sum(), 0);
    EXPECT_GT(event->time, straight);
    // 211 map units at 50/s plus a stop-turn-go and the braking phases. At full speed nothing is committed,
    // so braking starts at the braking point and the robot never passes the goal, quirk or not.
    EXPECT_LT(event->time, straight + 3.0) << "quirk " << quirk;
    EXPECT_LT(farthest_past, 2.5 / 3.0) << "quirk " << quirk;
  }
}

// ------------------------------------------------------------------ collisions

TEST(FleetCollisions, MoveIntoAWallIsRejectedAndFreezesTheRobot) {
  Fleet f = make_fleet(FleetParams{}, {{190.0, 150.0}});
  f.drive(0, 0.0, 50.0, 10.0);
  // Moves 1..20 (steps 2..21) keep the disc inside (190 + 420/72 + 4 <= 200); move 21, in step 22, would
  // reach 190 + 462/72 = 196.42, and 196.42 + 4 > 200.
  ASSERT_FALSE(f.advance(21 * kDt).has_value());
  const Vec2 before = pos(f, 0);
  EXPECT_NEAR(before.x(), 190.0 + accel_distance(20), 1e-9);
  EXPECT_EQ(f.collisions().sum(), 0);
  ASSERT_FALSE(f.advance(22 * kDt).has_value());
  EXPECT_EQ(pos(f, 0), before);
  EXPECT_EQ(vel(f, 0).norm(), 0.0);
  EXPECT_EQ(f.target_speeds()[0], 0.0);  // and the robot does not act after a rejected move
  // The rejection happens in step 22, whose end (22 dt) is the time: blocked from then.
  EXPECT_NEAR(f.frozen_until()[0], 22 * kDt + 0.5, 1e-12);
  EXPECT_EQ(f.collisions()(0, 0), 0);
  EXPECT_EQ(f.collisions()(0, 1), 0);
  EXPECT_EQ(f.collisions()(0, 2), 1);
  const auto log = f.drain_log();
  ASSERT_EQ(log.size(), 1u);
  EXPECT_EQ(log[0].kind, EventKind::kCollided);
  EXPECT_EQ(log[0].other_kind, ObjectKind::kWall);
  EXPECT_EQ(log[0].other, static_cast<std::int32_t>(Wall::kEast));
  EXPECT_NEAR(log[0].time, 22 * kDt, 1e-12);
  // Frozen while frozen_until = 52 dt lies beyond the step's end: steps 23..51 are skipped.
  for (int k = 23; k <= 51; ++k) {
    ASSERT_FALSE(f.advance(k * kDt).has_value());
    EXPECT_EQ(pos(f, 0), before) << "step " << k;
    EXPECT_EQ(f.target_speeds()[0], 0.0) << "step " << k;
  }
  // Step 52 ends at 22/60 + 0.5 s: the robot runs again, its move has target 0 (no motion), and the drive
  // acts at the step's end, setting the target to 50 again.
  ASSERT_FALSE(f.advance(52 * kDt).has_value());
  EXPECT_EQ(pos(f, 0), before);
  EXPECT_EQ(f.target_speeds()[0], 50.0);
  // Step 53: the drive resumes from rest.
  ASSERT_FALSE(f.advance(53 * kDt).has_value());
  EXPECT_NEAR(pos(f, 0).x(), before.x() + accel_distance(1), 1e-9);
  EXPECT_EQ(f.collisions().sum(), 1);
}

TEST(FleetCollisions, RobotRobotRejectionCountsOnlyForTheMover) {
  Fleet f = make_fleet(FleetParams{}, {{100.0, 100.0}, {120.0, 100.0}});
  f.drive(0, 0.0, 50.0, 10.0);
  // Touching counts: move 29, in step 30, would bring the centres to 120 - 100 - 870/72 < 8 apart (move 28
  // leaves 20 - 812/72 > 8).
  ASSERT_FALSE(f.advance(29 * kDt).has_value());
  EXPECT_EQ(f.collisions().sum(), 0);
  ASSERT_FALSE(f.advance(30 * kDt).has_value());
  EXPECT_NEAR(pos(f, 0).x(), 100.0 + accel_distance(28), 1e-9);
  EXPECT_EQ(vel(f, 0).norm(), 0.0);
  EXPECT_EQ(f.collisions()(0, 0), 1);
  EXPECT_EQ(f.collisions()(0, 1) + f.collisions()(0, 2), 0);
  EXPECT_EQ(f.collisions().row(1).sum(), 0);
  EXPECT_EQ(pos(f, 1), Vec2(120.0, 100.0));  // no push
  EXPECT_EQ(vel(f, 1).norm(), 0.0);
  const auto log = f.drain_log();
  ASSERT_EQ(log.size(), 1u);
  EXPECT_EQ(log[0].robot, 0);
  EXPECT_EQ(log[0].other_kind, ObjectKind::kRobot);
  EXPECT_EQ(log[0].other, 1);
  EXPECT_NEAR(log[0].time, 30 * kDt, 1e-12);  // the end of the step of the rejected move
}

TEST(FleetCollisions, CarriedBucketIsBlockedByAStoredBucketButBareRobotsDriveUnderBuckets) {
  // Robot 0 carries bucket 0 towards stored bucket 1; robot 1 carries nothing and drives under bucket 2.
  Fleet f = make_fleet(FleetParams{}, {{50.0, 50.0}, {50.0, 150.0}}, {{50.0, 50.0}, {70.0, 50.0}, {70.0, 150.0}});
  ASSERT_TRUE(f.pickup(0, 0, 2.5));
  f.drive(0, 0.0, 50.0, 1.0);
  f.drive(1, 0.0, 50.0, 1.0);
  // The buckets' gap is the robot-robot case's: move 29, in step 30, is rejected.
  ASSERT_FALSE(f.advance(30 * kDt).has_value());
  EXPECT_NEAR(pos(f, 0).x(), 50.0 + accel_distance(28), 1e-9);
  EXPECT_EQ(f.collisions()(0, 1), 1);
  EXPECT_EQ(f.collisions()(0, 0) + f.collisions()(0, 2), 0);
  EXPECT_EQ(f.bucket_positions().row(0), f.positions().row(0));
  const auto log = f.drain_log();
  ASSERT_EQ(log.size(), 1u);
  EXPECT_EQ(log[0].other_kind, ObjectKind::kBucket);
  EXPECT_EQ(log[0].other, 1);
  EXPECT_NEAR(log[0].time, 30 * kDt, 1e-12);

  // Both drives end at the act at the end of step 60 (1 s), robot 0's first: its block (30 dt + 0.5 s) has
  // just run out, so it acts.
  auto event = f.advance(10.0);
  ASSERT_TRUE(event.has_value());
  EXPECT_EQ(event->kind, EventKind::kCommandDone);
  EXPECT_EQ(event->robot, 0);
  EXPECT_NEAR(event->time, 1.0, 1e-12);
  event = f.advance(10.0);
  ASSERT_TRUE(event.has_value());
  EXPECT_EQ(event->kind, EventKind::kCommandDone);
  EXPECT_EQ(event->robot, 1);
  EXPECT_NEAR(event->time, 1.0, 1e-12);
  // Robot 1 went straight through x = 70: 59 moves (steps 2..60), 30 accelerating, 29 at full speed.
  EXPECT_NEAR(pos(f, 1).x(), 50.0 + 465.0 / 36.0 + 29.0 * 50.0 * kDt, 1e-9);
  EXPECT_EQ(f.collisions().row(1).sum(), 0);
  EXPECT_EQ(Vec2(f.bucket_positions().row(2).transpose()), Vec2(70.0, 150.0));
}

TEST(FleetCollisions, GoThruLetsRobotsPassThroughEachOther) {
  for (const bool interaction : {false, true}) {
    FleetParams params;
    params.robot_interaction = interaction;
    Fleet f = make_fleet(params, {{100.0, 100.0}, {130.0, 100.0}});
    f.drive(0, 0.0, 50.0, 10.0);
    f.drive(1, M_PI, 50.0, 10.0);
    // 61 steps: the drives act at the end of step 1, then 60 moves, 30 accelerating and 30 at full speed.
    ASSERT_FALSE(f.advance(61 * kDt).has_value());
    const double travelled = 465.0 / 36.0 + 25.0;
    if (!interaction) {
      EXPECT_NEAR(pos(f, 0).x(), 100.0 + travelled, 1e-9);
      EXPECT_NEAR(pos(f, 1).x(), 130.0 - travelled, 1e-9);
      EXPECT_EQ(f.collisions().sum(), 0);
    } else {
      EXPECT_GT(f.collisions().col(0).sum(), 0);
      EXPECT_GT(pos(f, 1).x() - pos(f, 0).x(), 8.0);
    }
  }
}

// ------------------------------------------------------------------ pickup and setdown

TEST(FleetBuckets, PickupAndSetdownRules) {
  // Bucket 0 at (52, 50); bucket 1 at (100, 50) is picked up later by robot 1.
  Fleet f = make_fleet(FleetParams{}, {{50.0, 50.0}, {100.0, 52.0}}, {{52.0, 50.0}, {100.0, 50.0}, {150.0, 50.0}});
  EXPECT_FALSE(f.pickup(0, 2, 2.5));  // out of reach
  EXPECT_TRUE(f.pickup(0, 0, 2.0));   // exactly at reach (2.0 away)
  EXPECT_EQ(pos(f, 0), Vec2(52.0, 50.0));  // snapped onto the bucket centre
  EXPECT_EQ(f.carrying()[0], 0);
  EXPECT_EQ(f.bucket_carriers()[0], 0);
  EXPECT_FALSE(f.pickup(0, 1, 100.0));  // already carrying
  EXPECT_FALSE(f.pickup(1, 0, 100.0));  // bucket already carried

  // Not at exactly zero speed: no pickup, no setdown.
  f.drive(0, M_PI / 2.0, 50.0, 3 * kDt);
  f.drive(1, M_PI / 2.0, 50.0, 3 * kDt);
  ASSERT_FALSE(f.advance(2 * kDt).has_value());
  EXPECT_GT(vel(f, 1).norm(), 0.0);
  EXPECT_FALSE(f.pickup(1, 1, 100.0));
  EXPECT_FALSE(f.setdown(0));
  // Braking from 5 at 5/3 per step lands on exactly 0.
  while (f.advance(1.0)) {
  }
  EXPECT_EQ(vel(f, 0).norm(), 0.0);
  EXPECT_EQ(vel(f, 1).norm(), 0.0);
  const Vec2 carried_at = f.bucket_positions().row(0).transpose();
  EXPECT_EQ(carried_at, pos(f, 0));
  EXPECT_TRUE(f.setdown(0));
  EXPECT_FALSE(f.setdown(0));  // not carrying any more
  EXPECT_EQ(f.carrying()[0], -1);
  EXPECT_EQ(f.bucket_carriers()[0], -1);
  f.drive(0, 0.0, 50.0, 0.5);
  ASSERT_EQ(f.advance(10.0)->kind, EventKind::kCommandDone);
  EXPECT_EQ(Vec2(f.bucket_positions().row(0).transpose()), carried_at);  // the bucket stayed
}

TEST(FleetBuckets, PickupFailsWhenTheBucketCentreIsNotLegal) {
  // Robot 1 touches the bucket's centre position (distance 8), so robot 0 cannot snap onto it: the
  // reference's pickup fails, and nothing changes.
  Fleet f = make_fleet(FleetParams{}, {{50.0, 50.0}, {60.0, 50.0}}, {{52.0, 50.0}});
  ASSERT_FALSE(f.is_position_free(0, Vec2(52.0, 50.0)));
  EXPECT_FALSE(f.pickup(0, 0, 2.5));
  EXPECT_EQ(pos(f, 0), Vec2(50.0, 50.0));
  EXPECT_EQ(vel(f, 0).norm(), 0.0);
  EXPECT_EQ(f.carrying()[0], -1);
  EXPECT_EQ(f.bucket_carriers()[0], -1);
  EXPECT_EQ(Vec2(f.bucket_positions().row(0).transpose()), Vec2(52.0, 50.0));
  // Robot 1 drives north until its drive ends at 0.5 s, after 29 moves: at (60, 50 + 870/72), it is
  // sqrt(8^2 + 12.08^2) = 14.5 > 8 from the bucket centre. Robot 0 stood still at rest, so the pickup now
  // succeeds and snaps it onto the bucket centre.
  f.drive(1, M_PI / 2.0, 50.0, 0.5);
  const auto event = f.advance(10.0);
  ASSERT_TRUE(event.has_value());
  ASSERT_EQ(event->kind, EventKind::kCommandDone);
  ASSERT_EQ(event->robot, 1);
  EXPECT_EQ(pos(f, 0), Vec2(50.0, 50.0));
  ASSERT_TRUE(f.is_position_free(0, Vec2(52.0, 50.0)));
  EXPECT_TRUE(f.pickup(0, 0, 2.5));
  EXPECT_EQ(pos(f, 0), Vec2(52.0, 50.0));
  EXPECT_EQ(f.carrying()[0], 0);
  EXPECT_EQ(f.bucket_carriers()[0], 0);
}

// ------------------------------------------------------------------ conflicts and evade

TEST(FleetConflicts, HeadOnMoveToRaisesAConflictForBothRobots) {
  Fleet f = make_fleet(FleetParams{}, {{100.0, 100.0}, {100.0, 180.0}});
  f.move_to(0, Vec2(100.0, 180.0));
  f.move_to(1, Vec2(100.0, 100.0));
  double conflict_time[2] = {-1.0, -1.0};
  for (int events = 0; events < 10 && (conflict_time[0] < 0.0 || conflict_time[1] < 0.0); ++events) {
    const auto event = f.advance(10.0);
    ASSERT_TRUE(event.has_value());
    ASSERT_EQ(event->kind, EventKind::kConflict);  // stop_mask stops on conflicts; the default reflex asks
    const int me = event->robot, other = 1 - me;
    EXPECT_EQ(event->other_kind, ObjectKind::kRobot);
    EXPECT_EQ(event->other, other);
    // Raised before this robot's move: the other is in the cone, closer than 12, not yet touching.
    const double gap = (pos(f, 0) - pos(f, 1)).norm();
    EXPECT_LT(gap, 12.0);
    EXPECT_GT(gap, 8.0);
    const Obstacle seen = f.cone_obstacle_of(me);
    EXPECT_EQ(seen.kind, ObjectKind::kRobot);
    EXPECT_EQ(seen.index, other);
    EXPECT_NEAR(seen.distance, gap, 1e-12);
    EXPECT_EQ(f.last_conflict_time()[me], event->time);
    if (conflict_time[me] < 0.0) conflict_time[me] = event->time;
    f.begin_hold(me, 5.0);
  }
  ASSERT_GE(conflict_time[0], 0.0);
  ASSERT_GE(conflict_time[1], 0.0);
  // Symmetric approach: both cross the 12-unit line within one step of each other (Gauss-Seidel order).
  EXPECT_LE(std::abs(conflict_time[0] - conflict_time[1]), kDt + 1e-12);
  EXPECT_EQ(f.collisions().sum(), 0);
}

TEST(FleetConflicts, EvadeReflexKeepsConflictsInTheKernelButLogsThem) {
  // Slightly offset so that "straight away from the other" has a sideways part (an exact head-on is a
  // symmetric livelock under the reference's evade).
  Fleet f = make_fleet(FleetParams{}, {{100.0, 100.0}, {103.0, 180.0}});
  f.set_reflex(-1, EventKind::kConflict, Reflex{ReflexKind::kEvade, 0.25});
  f.set_reflex(-1, EventKind::kBlocked, Reflex{ReflexKind::kEvade, 0.0});
  const Vec2 goals[2] = {{100.0, 180.0}, {103.0, 100.0}};
  f.move_to(0, goals[0]);
  f.move_to(1, goals[1]);
  int arrived = 0;
  while (const auto event = f.advance(120.0)) {
    EXPECT_EQ(event->kind, EventKind::kArrived);
    ++arrived;
  }
  EXPECT_EQ(arrived, 2);
  for (int i = 0; i < 2; ++i) EXPECT_LT((pos(f, i) - goals[i]).norm(), 2.5 / 3.0);
  const auto log = f.drain_log();
  EXPECT_GT(count_events(log, EventKind::kConflict, 0), 0);
  EXPECT_GT(count_events(log, EventKind::kConflict, 1), 0);
  EXPECT_GT(count_events(log, EventKind::kManoeuvreDone), 0);
}

TEST(FleetConflicts, BlockedAfterTheStuckEvaluations) {
  // A goal beyond the east wall makes the aim leave the map every evaluation, so the robot stands.
  for (const int stuck_steps : {3, 10}) {
    FleetParams params;
    params.stuck_evaluations = stuck_steps;
    Fleet f = make_fleet(params, {{100.0, 100.0}});
    f.move_to(0, Vec2(250.0, 100.0));
    const auto event = f.advance(10.0);
    ASSERT_TRUE(event.has_value());
    EXPECT_EQ(event->kind, EventKind::kBlocked);
    // The move_to is evaluated at the end of every step, at speed 0: evaluation k (1-based, at k dt)
    // counts k, and the first count beyond stuck_evaluations is k = stuck_steps + 1.
    EXPECT_NEAR(event->time, (stuck_steps + 1) * kDt, 1e-12);
    EXPECT_EQ(pos(f, 0), Vec2(100.0, 100.0));
  }
}

// Mean number of evade evaluations after the commitment, from entering evade to MANOEUVRE_DONE inclusive.
double mean_evade_steps(double dt, bool target_occupied, int trials) {
  FleetParams params;
  params.map = MapRect{1000.0, 1000.0};
  params.dt = dt;
  params.seed = 12345;
  params.stop_mask = bit(EventKind::kManoeuvreDone);
  const Vec2 centre(500.0, 500.0);
  // Robot 1 stands on robot 0's goal when the target should be occupied, far from robot 0.
  Fleet f = make_fleet(params, {centre, {800.0, 800.0}});
  f.move_to(0, target_occupied ? Vec2(800.0, 800.0) : Vec2(200.0, 200.0));
  f.hold(1, kInf);
  double total = 0.0;
  double started = 0.0;
  for (int trial = 0; trial < trials; ++trial) {
    // Point back to the centre so that the robot stays far from walls and robot 1.
    const Vec2 back = centre - pos(f, 0);
    f.set_heading(0, std::atan2(back.y(), back.x()));
    f.begin_evade(0, 0.0);
    const auto event = f.advance(kInf);
    if (!event || event->kind != EventKind::kManoeuvreDone || event->robot != 0) {
      ADD_FAILURE() << "expected robot 0's MANOEUVRE_DONE";
      return 0.0;
    }
    total += std::round((event->time - started) / dt) + 1.0;
    started = event->time;  // the next evade is evaluated in this same step
  }
  EXPECT_EQ(f.collisions().sum(), 0);
  return total / trials;
}

TEST(FleetEvade, ExitStepsAreGeometricWithTheRescaledProbability) {
  const int trials = 6000;
  struct Case {
    double dt;
    bool occupied;
    double p_ref;  // per reference step
  };
  // Free target: exit 0.5 per step. Occupied target: wait 0.7, else exit 0.5, so 0.3 * 0.5 per step.
  for (const Case c : {Case{kDt, false, 0.5}, Case{kDt / 2.0, false, 0.5}, Case{kDt, true, 0.15}}) {
    double p = c.p_ref;
    if (c.dt != kDt) p = 1.0 - std::pow(1.0 - c.p_ref, c.dt / kDt);
    if (c.occupied) p = (1.0 - 0.7) * 0.5;
    const double expected = 1.0 / p;
    const double standard_error = std::sqrt((1.0 - p) / (p * p) / trials);
    const double mean = mean_evade_steps(c.dt, c.occupied, trials);
    EXPECT_NEAR(mean, expected, 5.0 * standard_error) << "dt " << c.dt << " occupied " << c.occupied;
    // The rescaling is visible: at half the step the exit takes 1/(1 - sqrt(0.5)) = 3.41 steps, not 2.
    if (c.dt != kDt) {
      EXPECT_GT(mean, 3.0);
    }
  }
}

TEST(FleetEvade, CommitmentDrivesBlindlyAtFullSpeedFirst) {
  FleetParams params;
  params.stop_mask = bit(EventKind::kManoeuvreDone);
  Fleet f = make_fleet(params, {{100.0, 150.0}});
  f.move_to(0, Vec2(100.0, 250.0));
  for (int trial = 0; trial < 50; ++trial) {
    const double start = f.time();
    f.set_heading(0, trial % 2 ? 0.0 : M_PI);
    f.begin_evade(0, 0.25);
    EXPECT_EQ(f.target_speeds()[0], 50.0);
    const auto event = f.advance(kInf);
    ASSERT_TRUE(event.has_value());
    EXPECT_GE(event->time, start + 0.25 - 1e-9);
  }
}

// ------------------------------------------------------------------ aggression reflex

namespace aggression {

const Reflex kAggression{ReflexKind::kAggression, 0.3, 50.0, 0.0, 0.0};
const Obstacle robot_(int index) { return Obstacle{ObjectKind::kRobot, index, 10.0}; }

Fleet head_on(std::uint64_t seed) {
  FleetParams p;
  p.seed = seed;
  Fleet f = make_fleet(p, {{100.0, 150.0}, {110.0, 150.0}});
  f.set_heading(1, M_PI);
  return f;
}

bool backs_away(const Fleet& f, int robot, double heading_before) {
  return f.manoeuvre_kinds()[robot] == static_cast<std::int8_t>(ManoeuvreKind::kDrive) &&
         std::abs(std::remainder(f.headings()[robot] - (heading_before + M_PI), 2 * M_PI)) < 1e-12;
}

}  // namespace aggression

TEST(FleetAggression, DrawsThisRobotFirstThenTheOtherIfItNeverDrew) {
  Random probe(11);
  const double first = probe.uniform(), second = probe.uniform();
  Fleet f = aggression::head_on(11);
  f.apply_reflex_now(0, aggression::kAggression, aggression::robot_(1));
  EXPECT_EQ(f.aggression()[0], first);
  EXPECT_EQ(f.aggression()[1], second);
  const bool proceeds = first > second;
  EXPECT_EQ(f.manoeuvre_kinds()[0], static_cast<std::int8_t>(proceeds ? ManoeuvreKind::kProceed : ManoeuvreKind::kDrive));
}

TEST(FleetAggression, TieGoesToTheLowerIndexFromEitherSide) {
  const double first = Random(5).uniform();
  Fleet lower = aggression::head_on(5);
  lower.set_aggression(1, first);  // robot 0's draw will equal it
  lower.apply_reflex_now(0, aggression::kAggression, aggression::robot_(1));
  EXPECT_EQ(lower.manoeuvre_kinds()[0], static_cast<std::int8_t>(ManoeuvreKind::kProceed));
  Fleet higher = aggression::head_on(5);
  higher.set_aggression(0, first);
  higher.apply_reflex_now(1, aggression::kAggression, aggression::robot_(0));
  EXPECT_TRUE(aggression::backs_away(higher, 1, M_PI));
}

TEST(FleetAggression, TheOtherRobotsValueIsItsMostRecentDraw) {
  Fleet f = aggression::head_on(3);
  f.set_aggression(1, 1.0);  // above any draw: robot 0 yields
  f.apply_reflex_now(0, aggression::kAggression, aggression::robot_(1));
  EXPECT_TRUE(aggression::backs_away(f, 0, 0.0));
  f.set_aggression(1, 0.0);  // robot 1's latest draw is now the lowest value: robot 0 goes on
  f.set_heading(0, 0.0);
  f.apply_reflex_now(0, aggression::kAggression, aggression::robot_(1));
  EXPECT_EQ(f.manoeuvre_kinds()[0], static_cast<std::int8_t>(ManoeuvreKind::kProceed));
}

TEST(FleetAggression, BacksAwayFromAnythingButARobotWithoutDrawing) {
  for (const Obstacle& o : {Obstacle{ObjectKind::kBucket, 0, 5.0}, Obstacle{ObjectKind::kWall, 3, 5.0}, Obstacle{}}) {
    Fleet f = aggression::head_on(7);
    f.apply_reflex_now(0, aggression::kAggression, o);
    EXPECT_TRUE(aggression::backs_away(f, 0, 0.0));
    EXPECT_TRUE(std::isnan(f.aggression()[0]));
    EXPECT_TRUE(std::isnan(f.aggression()[1]));
  }
}

}  // namespace
}  // namespace ei
