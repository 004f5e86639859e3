// The interval books: hand-computed sums, counts and episodes of a scripted event sequence (times are sums of
// powers of two, so every expected value is exact), the restart at a window's opening, the faults a broken
// pairing leaves, and the fleet hook: a reflex-decided crossing booked exactly as its log pairs up.
#include "fleet_scene.hpp"
#include "interval_books.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace ei {
namespace {

using test::kInf;

Event decision(double t, int robot, ObjectKind met, std::int16_t action = -1, bool blocked = false) {
  return Event{t, robot, blocked ? EventKind::kBlocked : EventKind::kConflict, met, -1, action};
}
Event resume(double t, int robot) { return Event{t, robot, EventKind::kManoeuvreDone, ObjectKind::kNone, -1}; }

// Robot 0: conflict 1, resumed 1.5, blocked 4, resumed 4.25, conflict 6 (open). Robot 1: an arrival at 2
// (not booked), conflict 3 (open). Robot 2: nothing.
std::vector<Event> script() {
  return {decision(1.0, 0, ObjectKind::kRobot, 2),
          resume(1.5, 0),
          Event{2.0, 1, EventKind::kArrived, ObjectKind::kNone, -1},
          decision(3.0, 1, ObjectKind::kBucket, 0),
          decision(4.0, 0, ObjectKind::kNone, 1, /*blocked=*/true),
          resume(4.25, 0),
          decision(6.0, 0, ObjectKind::kWall, 0)};
}

IntervalBooks booked(const std::vector<Event>& events, bool keep = true) {
  IntervalBooks books(3);
  books.keep_episodes(keep);
  for (const Event& e : events) books.record(e);
  return books;
}

TEST(IntervalBooks, ScriptedSequenceGivesTheHandComputedSums) {
  const IntervalBooks books = booked(script());
  const Eigen::VectorXd active = books.active_seconds(8.0);
  const Eigen::VectorXd passive = books.passive_seconds(8.0);
  // Robot 0: active 0.5 + 0.25 + (8 - 6); passive 1 (from the start) + 2.5 + 1.75.
  EXPECT_EQ(active[0], 2.75);
  EXPECT_EQ(passive[0], 5.25);
  // Robot 1: passive until its conflict at 3, active since.
  EXPECT_EQ(active[1], 5.0);
  EXPECT_EQ(passive[1], 3.0);
  // Robot 2 never decided: all passive.
  EXPECT_EQ(active[2], 0.0);
  EXPECT_EQ(passive[2], 8.0);

  EXPECT_EQ(books.conflicts()[0], 2);
  EXPECT_EQ(books.blocked()[0], 1);
  EXPECT_EQ(books.conflicts()[1], 1);
  EXPECT_EQ(books.conflicts()[2] + books.blocked()[1] + books.blocked()[2], 0);
  const std::array<std::int64_t, 4> by_kind{1, 1, 1, 1};  // none (the blocked one), robot, bucket, wall
  EXPECT_EQ(books.decisions_by_kind(), by_kind);
  EXPECT_EQ(books.total_decisions(), 4);
  EXPECT_EQ(books.last_decision_time()[0], 6.0);
  EXPECT_EQ(books.last_resume_time()[0], 4.25);
  EXPECT_EQ(books.last_decision_time()[1], 3.0);
  EXPECT_EQ(books.last_resume_time()[1], -kInf);
  EXPECT_EQ(books.last_decision_time()[2], -kInf);
  EXPECT_TRUE(books.fault().empty());
}

TEST(IntervalBooks, EpisodesAreTheCompletedDecisionResumeDecisionTriples) {
  IntervalBooks books = booked(script());
  const Episodes e = books.take_episodes();
  // Robot 0's first two decisions are complete; its third, and robot 1's only one, are censored.
  ASSERT_EQ(e.size(), 2u);
  EXPECT_EQ(e.robot, (std::vector<std::int32_t>{0, 0}));
  EXPECT_EQ(e.conflict_time, (std::vector<double>{1.0, 4.0}));
  EXPECT_EQ(e.active, (std::vector<double>{0.5, 0.25}));
  EXPECT_EQ(e.passive, (std::vector<double>{2.5, 1.75}));
  EXPECT_EQ(e.action, (std::vector<std::int16_t>{2, 1}));  // each decision's own action
  // Robot 1's open decision at 3 is the earliest an episode still to come can start.
  EXPECT_EQ(books.settled(8.0), 3.0);
  EXPECT_EQ(books.settled(2.5), 2.5);
  EXPECT_EQ(booked({}).settled(7.0), 7.0);
}

TEST(IntervalBooks, EpisodesAreKeptOnlyWhenAskedAndHandedOverByRobotOnce) {
  EXPECT_EQ(booked(script(), /*keep=*/false).pending_episodes(), 0u);
  IntervalBooks books = booked(script());
  books.record(resume(6.5, 1));
  books.record(decision(7.0, 1, ObjectKind::kRobot, 3));  // completes robot 1's episode after robot 0's
  books.record(resume(7.25, 0));
  books.record(decision(7.5, 0, ObjectKind::kRobot));
  EXPECT_EQ(books.pending_episodes(), 4u);  // completed in robot order 0, 0, 1, 0
  const Episodes taken = books.take_episodes();
  EXPECT_EQ(taken.robot, (std::vector<std::int32_t>{0, 0, 0, 1}));  // by robot, each in time order
  EXPECT_EQ(taken.conflict_time, (std::vector<double>{1.0, 4.0, 6.0, 3.0}));
  EXPECT_EQ(taken.active, (std::vector<double>{0.5, 0.25, 1.25, 3.5}));
  EXPECT_EQ(taken.passive, (std::vector<double>{2.5, 1.75, 0.25, 0.5}));
  EXPECT_EQ(taken.action, (std::vector<std::int16_t>{2, 1, 0, 0}));
  EXPECT_EQ(books.pending_episodes(), 0u);
  EXPECT_EQ(books.take_episodes().size(), 0u);
  books.record(resume(8.0, 1));
  books.record(decision(9.0, 1, ObjectKind::kWall));
  const Episodes later = books.take_episodes();  // only the one completed since
  ASSERT_EQ(later.size(), 1u);
  EXPECT_EQ(later.conflict_time[0], 7.0);
  EXPECT_EQ(later.action[0], 3);
}

TEST(IntervalBooks, RestartClipsTheOpenIntervalsAndKeepsTheWholeRunTotal) {
  std::vector<Event> events = script();
  const Event last = events.back();
  events.pop_back();
  IntervalBooks books = booked(events);
  books.restart(5.0);
  EXPECT_EQ(books.active_seconds(5.0), Eigen::VectorXd::Zero(3));
  EXPECT_EQ(books.passive_seconds(5.0), Eigen::VectorXd::Zero(3));
  books.record(last);  // robot 0's conflict at 6
  const Eigen::VectorXd active = books.active_seconds(8.0);
  const Eigen::VectorXd passive = books.passive_seconds(8.0);
  EXPECT_EQ(active[0], 2.0);   // 6 -> 8
  EXPECT_EQ(passive[0], 1.0);  // 5 (the restart, inside the passive interval from 4.25) -> 6
  EXPECT_EQ(active[1], 3.0);   // the manoeuvre open since 3, counted from 5
  EXPECT_EQ(passive[1], 0.0);
  EXPECT_EQ(passive[2], 3.0);
  EXPECT_EQ(books.conflicts()[0], 1);
  EXPECT_EQ(books.blocked()[0], 0);
  EXPECT_EQ(books.conflicts()[1], 0);
  EXPECT_EQ(books.total_decisions(), 4);
  // Episodes are not clipped: robot 0's blocked decision at 4 completes with its whole intervals.
  const Episodes e = books.take_episodes();
  ASSERT_EQ(e.size(), 2u);
  EXPECT_EQ(e.active[1], 0.25);
  EXPECT_EQ(e.passive[1], 1.75);
}

TEST(IntervalBooks, ABrokenPairingIsRememberedFirstOnly) {
  IntervalBooks unhandled = booked({decision(1.0, 0, ObjectKind::kRobot), decision(2.0, 0, ObjectKind::kRobot)});
  EXPECT_NE(unhandled.fault().find("robot 0 decided at 2 s"), std::string::npos) << unhandled.fault();
  EXPECT_NE(unhandled.fault().find("went unhandled"), std::string::npos);
  EXPECT_EQ(unhandled.pending_episodes(), 0u);
  unhandled.record(resume(3.0, 1));
  EXPECT_EQ(unhandled.fault().find("robot 1"), std::string::npos) << "a later fault replaced the first";

  const IntervalBooks stray = booked({resume(1.0, 2)});
  EXPECT_NE(stray.fault().find("robot 2: a manoeuvre ended at 1 s that no decision started"), std::string::npos)
      << stray.fault();
  EXPECT_THROW(IntervalBooks(1).record(resume(1.0, 1)), std::invalid_argument);
}

// ------------------------------------------------------------------ the fleet hook

TEST(FleetIntervalBooks, BookEveryLoggedEventAsTheLogPairsUp) {
  FleetParams params;
  params.stop_mask = test::bit(EventKind::kArrived);
  Fleet f = test::make_fleet(params, {{100.0, 100.0}, {103.0, 180.0}, {60.0, 140.0}, {140.0, 143.0}});
  f.set_reflex(-1, EventKind::kConflict, Reflex{ReflexKind::kEvade, 0.25});
  f.set_reflex(-1, EventKind::kBlocked, Reflex{ReflexKind::kHold, 0.1});
  f.interval_books().keep_episodes(true);
  f.move_to(0, Vec2(100.0, 180.0));
  f.move_to(1, Vec2(103.0, 100.0));
  f.move_to(2, Vec2(140.0, 140.0));
  f.move_to(3, Vec2(60.0, 143.0));
  while (f.advance(30.0)) {
  }
  const std::vector<Event> log = f.drain_log();
  const IntervalBooks& books = f.interval_books();
  const double now = f.time();
  std::vector<double> active(4, 0.0), passive(4, 0.0), since(4, 0.0);
  std::vector<bool> in_manoeuvre(4, false);
  std::vector<double> last_decision(4, -kInf);
  std::size_t episodes = 0, decisions = 0;
  for (const Event& e : log) {
    const auto r = static_cast<std::size_t>(e.robot);
    const bool is_decision = e.kind == EventKind::kConflict || e.kind == EventKind::kBlocked;
    if (!is_decision && e.kind != EventKind::kManoeuvreDone) continue;
    ASSERT_NE(is_decision, in_manoeuvre[r]) << "robot " << e.robot << " at " << e.time;
    (in_manoeuvre[r] ? active : passive)[r] += e.time - since[r];
    if (is_decision) {
      ++decisions;
      if (std::isfinite(last_decision[r])) ++episodes;
      last_decision[r] = e.time;
    }
    since[r] = e.time;
    in_manoeuvre[r] = is_decision;
  }
  EXPECT_GT(decisions, 5u);
  EXPECT_EQ(books.total_decisions(), static_cast<std::int64_t>(decisions));
  EXPECT_EQ(books.pending_episodes(), episodes);
  const Eigen::VectorXd got_active = books.active_seconds(now);
  const Eigen::VectorXd got_passive = books.passive_seconds(now);
  for (std::size_t r = 0; r < 4; ++r) {
    (in_manoeuvre[r] ? active : passive)[r] += now - since[r];
    const auto i = static_cast<Eigen::Index>(r);
    EXPECT_EQ(got_active[i], active[r]) << "robot " << r;  // the same differences in the same order
    EXPECT_EQ(got_passive[i], passive[r]) << "robot " << r;
    EXPECT_EQ(f.last_conflict_time()[i], last_decision[r]);
    EXPECT_EQ(in_manoeuvre[r], f.manoeuvre_kinds()[i] != static_cast<std::int8_t>(ManoeuvreKind::kNone));
  }
  EXPECT_TRUE(books.fault().empty()) << books.fault();
}

}  // namespace
}  // namespace ei
