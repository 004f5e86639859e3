#include "tabular_learner.hpp"

#include "require.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace ei {
namespace {

bool is_rate(double v) { return v >= 0.0 && v <= 1.0; }

}  // namespace

double effectiveness_index(double active_s, double passive_s) {
  // The Python reward refuses negative intervals; here they would mean broken interval books.
  if (!(active_s >= 0.0) || !(passive_s >= 0.0)) {
    throw std::logic_error("EI intervals must be >= 0, got active " + std::to_string(active_s) + " s and passive " +
                           std::to_string(passive_s) + " s");
  }
  const double total = active_s + passive_s;
  return total == 0.0 ? 1.0 : active_s / total;
}

TabularLearner::TabularLearner(const LearnerParams& params, int n_robots, int n_states, int n_actions,
                               std::uint64_t seed)
    : params_(params), n_states_(n_states), n_actions_(n_actions), random_(seed) {
  require(is_rate(params.rho), "rho must be in [0, 1]");
  require(is_rate(params.epsilon), "epsilon must be in [0, 1]");
  require(is_rate(params.gamma), "gamma must be in [0, 1]");
  require(n_robots >= 0, "n_robots must be >= 0");
  require(n_states >= 1, "n_states must be >= 1");
  require(n_actions >= 1, "n_actions must be >= 1");
  const std::size_t rows = static_cast<std::size_t>(n_robots) * static_cast<std::size_t>(n_states);
  dense_ = rows * static_cast<std::size_t>(n_actions) <= kDenseValues;
  if (dense_) {
    values_.assign(rows * static_cast<std::size_t>(n_actions), 0.0);
    visited_.assign(rows, 0);
  }
  rows_.resize(static_cast<std::size_t>(n_robots));
  previous_action_.assign(static_cast<std::size_t>(n_robots), -1);
  previous_state_.assign(static_cast<std::size_t>(n_robots), 0);
  ties_.reserve(static_cast<std::size_t>(n_actions));
}

void TabularLearner::check(int robot, int state) const {
  if (robot < 0 || robot >= robot_count()) {
    throw std::invalid_argument("robot index " + std::to_string(robot) + " out of range [0, " +
                                std::to_string(robot_count()) + ")");
  }
  if (state < 0 || state >= n_states_) {
    throw std::invalid_argument("state " + std::to_string(state) + " out of range [0, " + std::to_string(n_states_) +
                                ")");
  }
}

std::size_t TabularLearner::dense_row(int robot, int state) const {
  return static_cast<std::size_t>(robot) * static_cast<std::size_t>(n_states_) + static_cast<std::size_t>(state);
}

double* TabularLearner::row(int robot, int state) {
  if (dense_) {
    const std::size_t r = dense_row(robot, state);
    visited_[r] = 1;
    return values_.data() + r * static_cast<std::size_t>(n_actions_);
  }
  auto& rows = rows_[static_cast<std::size_t>(robot)];
  const auto [it, inserted] = rows.try_emplace(state, values_.size());
  if (inserted) values_.resize(values_.size() + static_cast<std::size_t>(n_actions_), 0.0);
  return values_.data() + it->second;
}

const double* TabularLearner::find_row(int robot, int state) const {
  if (dense_) {
    const std::size_t r = dense_row(robot, state);
    return visited_[r] ? values_.data() + r * static_cast<std::size_t>(n_actions_) : nullptr;
  }
  const auto& rows = rows_[static_cast<std::size_t>(robot)];
  const auto it = rows.find(state);
  return it == rows.end() ? nullptr : values_.data() + it->second;
}

int TabularLearner::decide(int robot, int state, double active_s, double passive_s) {
  check(robot, state);
  const auto r = static_cast<std::size_t>(robot);
  if (previous_action_[r] >= 0) {
    update(robot, previous_action_[r], effectiveness_index(active_s, passive_s), previous_state_[r], state);
  }
  const int action = choose(robot, state);
  previous_action_[r] = action;
  previous_state_[r] = state;
  return action;
}

void TabularLearner::update(int robot, int action, double cost, int state, int next_state) {
  check(robot, state);
  check(robot, next_state);
  require(action >= 0 && action < n_actions_, "action out of range");
  // Both rows exist before either is read: creating one may move the storage.
  row(robot, state);
  double target = cost;
  if (params_.multistate) {
    const double* next = row(robot, next_state);
    // The bootstrap reads the next state's row before this update, also when s' == s (as Python does).
    target = cost + params_.gamma * *std::min_element(next, next + n_actions_);
  }
  double& q = row(robot, state)[action];
  q += params_.rho * (target - q);
}

int TabularLearner::choose(int robot, int state) {
  check(robot, state);
  const double* q = row(robot, state);
  if (random_.uniform() < params_.epsilon) {
    return static_cast<int>(random_.index(static_cast<std::uint64_t>(n_actions_)));
  }
  const double smallest = *std::min_element(q, q + n_actions_);
  ties_.clear();
  for (int a = 0; a < n_actions_; ++a) {
    if (q[a] == smallest) ties_.push_back(a);
  }
  if (ties_.size() == 1) return ties_.front();
  return ties_[random_.index(ties_.size())];
}

int TabularLearner::greedy(int robot, int state) const {
  check(robot, state);
  const double* q = find_row(robot, state);
  if (q == nullptr) return 0;  // an unvisited row is all zeros
  return static_cast<int>(std::min_element(q, q + n_actions_) - q);
}

std::vector<double> TabularLearner::q_row(int robot, int state) const {
  check(robot, state);
  const double* q = find_row(robot, state);
  if (q == nullptr) return std::vector<double>(static_cast<std::size_t>(n_actions_), 0.0);
  return {q, q + n_actions_};
}

std::vector<int> TabularLearner::visited_states(int robot) const {
  check(robot, 0);
  std::vector<int> states;
  if (dense_) {
    for (int state = 0; state < n_states_; ++state)
      if (visited_[dense_row(robot, state)]) states.push_back(state);
    return states;
  }
  for (const auto& entry : rows_[static_cast<std::size_t>(robot)]) states.push_back(entry.first);
  std::sort(states.begin(), states.end());
  return states;
}

}  // namespace ei
