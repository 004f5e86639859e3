// The paper's active and passive intervals (section 3), booked per robot as the fleet logs its events.
//
// A decision (a conflict or blocked event) opens an active interval; the end of the manoeuvre that answers it
// (kManoeuvreDone) closes it and opens a passive one, which the robot's next decision closes. The start of a
// run counts as a resume, so the time before a robot's first decision is passive. Every robot is therefore in
// exactly one open interval at any time, and a sum is its closed intervals plus the open one up to the
// reading time.
//
// An episode is a decision, its manoeuvre's end and the robot's next decision: its active and passive seconds
// are what the first decision's choice cost (its EI). The last decision of each robot stays open (censored),
// exactly as an online learner never sees its cost. Episodes are kept, when asked for, only until the caller
// takes them, so memory stays flat over any run the caller drains.
#pragma once

#include "event.hpp"

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace ei {

/// Completed episodes as columns, ordered by robot, each robot's in time order.
struct Episodes {
  std::vector<std::int32_t> robot;
  std::vector<double> conflict_time;  ///< s: the decision whose choice the episode costs
  std::vector<double> active;         ///< s: from that decision to its manoeuvre's end
  std::vector<double> passive;        ///< s: from then to the robot's next decision
  std::vector<std::int16_t> action;   ///< the decision's Event::action (the kernel learner's choice, or -1)

  std::size_t size() const { return robot.size(); }
};

class IntervalBooks {
 public:
  using Counts = Eigen::Matrix<std::int64_t, Eigen::Dynamic, 1>;

  /// @brief Books for `robots` robots, every one in a passive interval that opened at time 0.
  explicit IntervalBooks(int robots = 0);

  /// @brief Books one logged event; kinds other than kConflict, kBlocked and kManoeuvreDone are ignored.
  /// A decision inside an open active interval, or a manoeuvre end outside one, breaks the pairing the books
  /// rely on: it is remembered in fault() (the first one) and booked as well as it can be.
  void record(const Event& event);
  /// @brief Forgets the sums and counts before `now` (s, no earlier than any booked event); the open intervals
  /// go on from `now`, and total_decisions(), the episodes and the latest times are kept.
  void restart(double now);

  /// @brief Per robot, active seconds since the last restart, the open interval counted up to `now` (s).
  Eigen::VectorXd active_seconds(double now) const;
  /// @brief Per robot, passive seconds since the last restart, the open interval counted up to `now` (s).
  Eigen::VectorXd passive_seconds(double now) const;

  /// @brief Per robot, conflict and blocked decisions since the last restart.
  const Counts& conflicts() const { return conflicts_; }
  const Counts& blocked() const { return blocked_; }
  /// @brief Decisions since the last restart by what was met (indexed by ObjectKind: none, robot, bucket, wall).
  const std::array<std::int64_t, 4>& decisions_by_kind() const { return by_kind_; }
  /// @brief Decisions over the whole run, never restarted.
  std::int64_t total_decisions() const { return total_decisions_; }

  /// @brief Per robot, the time of its latest decision and of its latest manoeuvre end (s; -inf before the first).
  const Eigen::VectorXd& last_decision_time() const { return last_decision_; }
  const Eigen::VectorXd& last_resume_time() const { return last_resume_; }

  /// @brief Keep completed episodes for episodes() (off by default: a caller that never takes them would
  /// otherwise grow them without end).
  void keep_episodes(bool keep) { keep_episodes_ = keep; }
  bool keeps_episodes() const { return keep_episodes_; }
  /// @brief How many completed episodes wait to be taken.
  std::size_t pending_episodes() const { return pending_.size(); }
  /// @brief Hands over the episodes not yet taken, ordered by robot (each robot's in time order), and forgets
  /// them. Robot order is what the telemetry's per-robot tables want, and a counting sort here is linear.
  Episodes take_episodes();
  /// @brief The time before which no episode not yet completed can start: every one still to come starts at a
  /// robot's latest decision or at a later one, and no event is booked before `now` (s) from here on.
  double settled(double now) const;

  /// @brief Empty while every decision and manoeuvre end alternated per robot; else what went wrong first.
  const std::string& fault() const { return fault_; }

  int robot_count() const { return static_cast<int>(since_.size()); }

 private:
  void decision(int robot, double time, EventKind kind, ObjectKind met, std::int16_t action);
  void resume(int robot, double time);
  void note_fault(const std::string& what);

  Eigen::VectorXd active_, passive_;  // closed intervals since the last restart, s
  Eigen::VectorXd since_;             // start of each robot's open interval (or the restart time), s
  std::vector<std::uint8_t> in_manoeuvre_;  // 1: the open interval is active
  Eigen::VectorXd last_decision_, last_resume_;
  std::vector<std::int16_t> action_;  // the latest decision's action, for its episode
  Counts conflicts_, blocked_;
  std::array<std::int64_t, 4> by_kind_{};
  std::int64_t total_decisions_ = 0;
  bool keep_episodes_ = false;
  struct Episode {  // one row of Episodes, kept as a row: one append per decision on the stepper's path
    double conflict_time, active, passive;
    std::int32_t robot;
    std::int16_t action;
  };
  std::vector<Episode> pending_;  // in the order they completed
  std::string fault_;
};

}  // namespace ei
