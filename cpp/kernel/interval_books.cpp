#include "interval_books.hpp"

#include "require.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace ei {

IntervalBooks::IntervalBooks(int robots) {
  require(robots >= 0, "robots must be >= 0");
  const auto n = static_cast<Eigen::Index>(robots);
  active_ = Eigen::VectorXd::Zero(n);
  passive_ = Eigen::VectorXd::Zero(n);
  since_ = Eigen::VectorXd::Zero(n);
  in_manoeuvre_.assign(static_cast<std::size_t>(robots), 0);
  last_decision_ = Eigen::VectorXd::Constant(n, -std::numeric_limits<double>::infinity());
  last_resume_ = Eigen::VectorXd::Constant(n, -std::numeric_limits<double>::infinity());
  action_.assign(static_cast<std::size_t>(robots), -1);
  conflicts_ = Counts::Zero(n);
  blocked_ = Counts::Zero(n);
}

void IntervalBooks::record(const Event& event) {
  switch (event.kind) {
    case EventKind::kConflict:
    case EventKind::kBlocked:
      decision(event.robot, event.time, event.kind, event.other_kind, event.action);
      break;
    case EventKind::kManoeuvreDone:
      resume(event.robot, event.time);
      break;
    default:
      break;
  }
}

void IntervalBooks::decision(int robot, double time, EventKind kind, ObjectKind met, std::int16_t action) {
  require(robot >= 0 && robot < robot_count(), "event robot out of range");
  require(met >= ObjectKind::kNone && met <= ObjectKind::kWall, "event other_kind out of range");
  const auto r = static_cast<std::size_t>(robot);
  if (in_manoeuvre_[r]) {
    std::ostringstream what;
    what << "robot " << robot << " decided at " << time << " s inside the manoeuvre of its decision at "
         << last_decision_[robot] << " s (that conflict went unhandled)";
    note_fault(what.str());
    active_[robot] += time - since_[robot];
  } else {
    passive_[robot] += time - since_[robot];
    if (keep_episodes_ && std::isfinite(last_decision_[robot])) {
      const double decided = last_decision_[robot], resumed = last_resume_[robot];
      pending_.push_back(Episode{decided, resumed - decided, time - resumed, robot, action_[r]});
    }
  }
  since_[robot] = time;
  in_manoeuvre_[r] = 1;
  last_decision_[robot] = time;
  action_[r] = action;
  ++(kind == EventKind::kBlocked ? blocked_ : conflicts_)[robot];
  ++by_kind_[static_cast<std::size_t>(met)];
  ++total_decisions_;
}

void IntervalBooks::resume(int robot, double time) {
  require(robot >= 0 && robot < robot_count(), "event robot out of range");
  const auto r = static_cast<std::size_t>(robot);
  if (in_manoeuvre_[r]) {
    active_[robot] += time - since_[robot];
  } else {
    std::ostringstream what;
    what << "robot " << robot << ": a manoeuvre ended at " << time << " s that no decision started";
    note_fault(what.str());
    passive_[robot] += time - since_[robot];
  }
  since_[robot] = time;
  in_manoeuvre_[r] = 0;
  last_resume_[robot] = time;
}

void IntervalBooks::note_fault(const std::string& what) {
  if (fault_.empty()) fault_ = what;
}

void IntervalBooks::restart(double now) {
  active_.setZero();
  passive_.setZero();
  since_.setConstant(now);
  conflicts_.setZero();
  blocked_.setZero();
  by_kind_.fill(0);
}

Eigen::VectorXd IntervalBooks::active_seconds(double now) const {
  Eigen::VectorXd out = active_;
  for (Eigen::Index i = 0; i < out.size(); ++i) {
    if (in_manoeuvre_[static_cast<std::size_t>(i)]) out[i] += now - since_[i];
  }
  return out;
}

Eigen::VectorXd IntervalBooks::passive_seconds(double now) const {
  Eigen::VectorXd out = passive_;
  for (Eigen::Index i = 0; i < out.size(); ++i) {
    if (!in_manoeuvre_[static_cast<std::size_t>(i)]) out[i] += now - since_[i];
  }
  return out;
}

Episodes IntervalBooks::take_episodes() {
  // A counting sort: each robot's first slot, then every episode into the next slot of its robot.
  std::vector<std::size_t> next(static_cast<std::size_t>(robot_count()) + 1, 0);
  for (const Episode& e : pending_) ++next[static_cast<std::size_t>(e.robot) + 1];
  for (std::size_t r = 1; r < next.size(); ++r) next[r] += next[r - 1];
  const std::size_t n = pending_.size();
  Episodes out;
  out.robot.resize(n);
  out.conflict_time.resize(n);
  out.active.resize(n);
  out.passive.resize(n);
  out.action.resize(n);
  for (const Episode& e : pending_) {
    const std::size_t slot = next[static_cast<std::size_t>(e.robot)]++;
    out.robot[slot] = e.robot;
    out.conflict_time[slot] = e.conflict_time;
    out.active[slot] = e.active;
    out.passive[slot] = e.passive;
    out.action[slot] = e.action;
  }
  pending_.clear();  // keeps its storage for the next drain interval
  return out;
}

double IntervalBooks::settled(double now) const {
  // A robot that never decided has -inf here, but its first episode starts at a decision still to come.
  double earliest = now;
  for (Eigen::Index i = 0; i < last_decision_.size(); ++i) {
    if (std::isfinite(last_decision_[i])) earliest = std::min(earliest, last_decision_[i]);
  }
  return earliest;
}

}  // namespace ei
