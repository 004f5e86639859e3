// The corrected move controller and time advance of the reference (sections 3, 7, 11 of the reference
// sheet): committed braking, frustration at every braking evaluation, the robot's own stuck count, aiming
// with the whole disc, turning at rest without stopping, GoThru for carried buckets, and reference steps.
#include "fleet.hpp"
#include "fleet_scene.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace ei {
namespace {

using test::bit;
using test::kDt;
using test::kInf;
using test::make_fleet;
using test::pos;

double speed(const Fleet& f, int i) { return f.velocities().row(i).norm(); }

// Steps one fixed dt at a time until robot 0 arrives; returns the largest frustration seen on the way and
// whether its speed ever rose again after it had first fallen.
struct Approach {
  double max_frustration = 0.0;
  bool reaccelerated = false;
  bool arrived = false;
};
Approach approach(Fleet& f) {
  Approach out;
  double previous = 0.0;
  bool braking = false;
  while (f.time() < 30.0) {
    const auto event = f.advance(f.time() + kDt);
    out.max_frustration = std::max(out.max_frustration, f.frustrations()[0]);
    if (event) {
      out.arrived = event->kind == EventKind::kArrived && event->robot == 0;
      break;
    }
    const double v = speed(f, 0);
    if (v < previous - 1e-12) braking = true;
    if (braking && v > previous + 1e-12) out.reaccelerated = true;
    previous = v;
  }
  return out;
}

TEST(ReferenceMove, ALoneRobotBrakesOnceCommittedUntilAtRest) {
  // Nothing in sight: one braking decision (frustration (0 + 1) / 2 = 0.5), then no evaluation until rest.
  Fleet f = make_fleet(FleetParams{}, {{50.0, 150.0}});
  f.move_to(0, Vec2(150.0, 150.0));
  const Approach a = approach(f);
  EXPECT_TRUE(a.arrived);
  EXPECT_FALSE(a.reaccelerated);
  EXPECT_DOUBLE_EQ(a.max_frustration, 0.5);
}

TEST(ReferenceMove, EveryBrakingEvaluationWithSomethingInSightGrowsFrustration) {
  // A robot parked beside the goal (outside the cone once the mover is close, but within its look-ahead)
  // makes every step of the braking an evaluation, each halving frustration's distance to 1.
  FleetParams params;
  params.stop_mask = bit(EventKind::kArrived);
  Fleet f = make_fleet(params, {{50.0, 150.0}, {150.0, 160.0}});
  f.hold(1, kInf);
  f.move_to(0, Vec2(150.0, 150.0), /*detect_conflicts=*/false);
  const Approach a = approach(f);
  EXPECT_TRUE(a.arrived);
  EXPECT_GT(a.max_frustration, 0.999);
}

TEST(ReferenceMove, TheStuckCountBelongsToTheRobotAndOutlivesAMove) {
  // A goal beyond the east wall: the aim leaves the map every evaluation, so the robot stands. The move is
  // evaluated at the end of each step: evaluations at dt .. 4 dt count 1 .. 4, and 4 > 3 fires. A new
  // move_to does not reset the count, and the blocked decision ends the robot's act in step 4: the next
  // evaluation at rest, at the end of step 5, counts 5 and fires again.
  FleetParams params;
  params.reference_steps = false;
  Fleet f = make_fleet(params, {{100.0, 100.0}});
  f.move_to(0, Vec2(250.0, 100.0));
  auto event = f.advance(10.0);
  ASSERT_TRUE(event.has_value());
  ASSERT_EQ(event->kind, EventKind::kBlocked);
  EXPECT_NEAR(event->time, 4 * kDt, 1e-12);
  f.move_to(0, Vec2(250.0, 120.0));
  event = f.advance(10.0);
  ASSERT_TRUE(event.has_value());
  EXPECT_EQ(event->kind, EventKind::kBlocked);
  EXPECT_NEAR(event->time, 5 * kDt, 1e-12);
}

TEST(ReferenceMove, AimingKeepsTheWholeDiscOnTheMap) {
  // A goal 2 units from the west wall cannot hold a disc of radius 4: the robot never drives into the wall,
  // it stands until the stuck rule fires.
  Fleet f = make_fleet(FleetParams{}, {{50.0, 150.0}});
  f.move_to(0, Vec2(2.0, 150.0));
  const auto event = f.advance(10.0);
  ASSERT_TRUE(event.has_value());
  EXPECT_EQ(event->kind, EventKind::kBlocked);
  EXPECT_EQ(f.collisions().sum(), 0);
  EXPECT_EQ(pos(f, 0), Vec2(50.0, 150.0));
}

TEST(ReferenceMove, ARobotAtRestTurnsAndGoesInTheSameStep) {
  // Leaving an uncommitted evade (exit probability 1) at rest, heading east with target speed vmax: in the
  // same act (the end of step 1, before which the robot had no target and did not move) the move turns north
  // to the goal and keeps the target speed, without a step of stopping, so step 2's move takes it a dt^2
  // north.
  FleetParams params;
  params.evade_exit_probability = 1.0;
  Fleet f = make_fleet(params, {{100.0, 100.0}});
  f.move_to(0, Vec2(100.0, 200.0));
  f.begin_evade(0, 0.0);
  ASSERT_FALSE(f.advance(kDt).has_value());
  EXPECT_EQ(pos(f, 0), Vec2(100.0, 100.0));
  EXPECT_EQ(f.manoeuvre_kinds()[0], static_cast<std::int8_t>(ManoeuvreKind::kNone));
  EXPECT_NEAR(f.headings()[0], M_PI / 2.0, 1e-12);
  EXPECT_EQ(f.target_speeds()[0], 50.0);
  ASSERT_FALSE(f.advance(2 * kDt).has_value());
  EXPECT_NEAR(pos(f, 0).x(), 100.0, 1e-12);
  EXPECT_NEAR(pos(f, 0).y(), 100.0 + 100.0 * kDt * kDt, 1e-12);
}

TEST(ReferenceMove, ARejectedMoveEndsTheTurnEvenWithoutAPenalty) {
  // With no collision penalty the robot is not frozen, yet its rejected move still ends its turn, and a
  // stopping COLLIDED event reaches the caller.
  FleetParams params;
  params.collision_penalty = 0.0;
  params.stop_mask = bit(EventKind::kCollided);
  Fleet f = make_fleet(params, {{195.0, 150.0}});
  f.drive(0, 0.0, 50.0, 10.0);
  const auto event = f.advance(10.0);
  ASSERT_TRUE(event.has_value());
  EXPECT_EQ(event->kind, EventKind::kCollided);
  EXPECT_EQ(event->other_kind, ObjectKind::kWall);
  EXPECT_EQ(f.collisions()(0, 2), 1);
}

TEST(ReferenceGoThru, CarriedBucketsPassThroughCarriedButNotStoredBuckets) {
  FleetParams params;
  params.robot_interaction = false;
  // Two carriers head-on along y = 100, and a third carrier heading for a stored bucket at (100, 200).
  Fleet f = make_fleet(params, {{100.0, 100.0}, {130.0, 100.0}, {70.0, 200.0}},
                       {{100.0, 100.0}, {130.0, 100.0}, {70.0, 200.0}, {100.0, 200.0}});
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(f.pickup(i, i, 2.5));
  f.drive(0, 0.0, 50.0, 10.0);
  f.drive(1, M_PI, 50.0, 10.0);
  f.drive(2, 0.0, 50.0, 10.0);
  ASSERT_FALSE(f.advance(60 * kDt).has_value());
  EXPECT_GT(pos(f, 0).x(), 130.0);
  EXPECT_LT(pos(f, 1).x(), 100.0);
  EXPECT_EQ(f.collisions().row(0).sum() + f.collisions().row(1).sum(), 0);
  EXPECT_GT(f.collisions()(2, 1), 0);        // by a bucket
  EXPECT_LT(pos(f, 2).x(), 100.0 - 8.0 + 1e-9);
}

TEST(ReferenceSteps, StepsRunToTheNextEventWithinTheBounds) {
  FleetParams params;
  params.reference_steps = true;
  Fleet f = make_fleet(params, {{100.0, 100.0}});
  // Nothing pending: steps of max_step, the last cut at until.
  f.hold(0, kInf);
  ASSERT_FALSE(f.advance(1.0).has_value());
  EXPECT_EQ(f.steps_taken(), 7u);  // 6 x 0.144 = 0.864, then 0.136
  EXPECT_DOUBLE_EQ(f.time(), 1.0);
  // A wake 0.05 s ahead ends the step there; one 0.001 s ahead is reached by a min_step.
  ASSERT_FALSE(f.advance(kInf, 1.05).has_value());
  EXPECT_NEAR(f.time(), 1.05, 1e-12);
  EXPECT_EQ(f.steps_taken(), 8u);
  ASSERT_FALSE(f.advance(kInf, f.time() + 0.001).has_value());
  EXPECT_NEAR(f.time(), 1.05 + kDt, 1e-12);
  // A checkpoint returns control without shaping the step.
  ASSERT_FALSE(f.advance(kInf, kInf, f.time() + 0.001).has_value());
  EXPECT_NEAR(f.time(), 1.05 + kDt + 0.144, 1e-12);
}

TEST(ReferenceSteps, AnAccelerationEndsOnItsOwnEvent) {
  // The drive acts at the end of the first step (0.144 s: nothing pending, the robot has no target yet);
  // from rest to 50 then takes 0.5 s, to 0.644 s: steps of 0.144 to 0.288, 0.432 and 0.576, then the
  // acceleration's own event cuts the next step to 0.068. After that nothing is pending until the drive's
  // end at 10 s: max_step again. Checkpoints return after every step without shaping any. In double
  // precision: single_precision.hpp's rounding is pinned in SinglePrecision.* and the Python kernel tests.
  FleetParams params;
  params.reference_steps = true;
  params.float_velocity_quirk = false;
  Fleet f = make_fleet(params, {{20.0, 150.0}});
  f.drive(0, 0.0, 50.0, 10.0);
  const double ends[] = {0.144, 0.288, 0.432, 0.576, 0.644, 0.788};
  const double speeds[] = {0.0, 14.4, 28.8, 43.2, 50.0, 50.0};
  for (int k = 0; k < 6; ++k) {
    ASSERT_FALSE(f.advance(kInf, kInf, f.time() + 0.001).has_value());
    EXPECT_EQ(f.steps_taken(), static_cast<std::uint64_t>(k + 1));
    EXPECT_NEAR(f.time(), ends[k], 1e-12) << "step " << k + 1;
    EXPECT_NEAR(speed(f, 0), speeds[k], 1e-9) << "step " << k + 1;
    if (k == 4) {
      // Euler: x gains v_k * h_k with v = 14.4, 28.8, 43.2 over 0.144 s each, then 50 over 0.068 s.
      EXPECT_NEAR(pos(f, 0).x(), 20.0 + 0.144 * (14.4 + 28.8 + 43.2) + 0.068 * 50.0, 1e-9);
    }
  }
}

TEST(ReferenceSteps, EvadeProbabilitiesArePerEvaluation) {
  // With reference steps the exit probability 0.5 is drawn once per evaluation, whatever the step length:
  // the evaluations until the exit are geometric with mean 2.
  FleetParams params;
  params.map = MapRect{1000.0, 1000.0};
  params.reference_steps = true;
  params.seed = 99;
  params.stop_mask = bit(EventKind::kManoeuvreDone);
  Fleet f = make_fleet(params, {{500.0, 500.0}});
  f.move_to(0, Vec2(200.0, 200.0));
  const int trials = 4000;
  double evaluations = 0.0;
  for (int trial = 0; trial < trials; ++trial) {
    const Vec2 back = Vec2(500.0, 500.0) - pos(f, 0);
    f.set_heading(0, std::atan2(back.y(), back.x()));
    const auto before = f.steps_taken();
    f.begin_evade(0, 0.0);
    const auto event = f.advance(kInf);
    ASSERT_TRUE(event.has_value());
    ASSERT_EQ(event->kind, EventKind::kManoeuvreDone);
    evaluations += static_cast<double>(f.steps_taken() - before) + 1.0;
  }
  const double standard_error = std::sqrt(0.5 / 0.25 / trials);
  EXPECT_NEAR(evaluations / trials, 2.0, 5.0 * standard_error);
}

}  // namespace
}  // namespace ei
