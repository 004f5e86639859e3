// Fleet stepper tests: hand-computed kinematics and event timing, the collision rules of reference
// section 4, move/evade behaviour of sections 7 and 9, and invariants of long random runs.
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
using test::kDt;
using test::kInf;
using test::kRadius;
using test::make_fleet;
using test::pos;
using test::vel;

// Distance covered in k Euler moves from rest while still accelerating (k <= 30).
double accel_distance(int k) { return k * (k + 1) / 72.0; }

int count_events(const std::vector<Event>& log, EventKind kind, int robot = -1) {
  return static_cast<int>(std::count_if(log.begin(), log.end(), [&](const Event& e) {
    return e.kind == kind && (robot < 0 || e.robot == robot);
  }));
}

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
