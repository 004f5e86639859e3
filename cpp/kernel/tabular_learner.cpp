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
    : params_(params), n_states_(n_states), n_actions_(n_actions), random_(seed), mersenne_(seed) {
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
  if (params.classes.empty()) return;
  require(params.classes.size() == static_cast<std::size_t>(n_actions), "classes must give one class per action");
  require(!params.multistate && n_states == 1, "a learner with classes is stateless (one state, no bootstrap)");
  for (int a = 0; a < n_actions; ++a) {
    const int cls = params.classes[static_cast<std::size_t>(a)];
    require(cls >= 0 && cls < n_actions, "a class index must be in [0, actions)");
    if (static_cast<std::size_t>(cls) >= members_.size()) members_.resize(static_cast<std::size_t>(cls) + 1);
    members_[static_cast<std::size_t>(cls)].push_back(a);
  }
  for (const auto& members : members_) require(!members.empty(), "every class index below the largest needs an action");
  class_values_.assign(static_cast<std::size_t>(n_robots) * members_.size(), 0.0);
  scratch_.reserve(static_cast<std::size_t>(n_actions));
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
  if (!members_.empty()) {
    double& c = class_values_[static_cast<std::size_t>(robot) * members_.size() +
                              static_cast<std::size_t>(params_.classes[static_cast<std::size_t>(action)])];
    c += params_.rho * (cost - c);
  }
}

int TabularLearner::epsilon_greedy(const double* q, int n) {
  if (draw_uniform() < params_.epsilon) return static_cast<int>(draw_index(static_cast<std::uint64_t>(n)));
  const double smallest = *std::min_element(q, q + n);
  ties_.clear();
  for (int a = 0; a < n; ++a) {
    if (q[a] == smallest) ties_.push_back(a);
  }
  if (ties_.size() == 1) return ties_.front();
  return ties_[draw_index(ties_.size())];
}

int TabularLearner::choose(int robot, int state) {
  check(robot, state);
  const double* q = row(robot, state);
  if (members_.empty()) return epsilon_greedy(q, n_actions_);
  const int cls = epsilon_greedy(class_values_.data() + static_cast<std::size_t>(robot) * members_.size(),
                                 class_count());
  const auto& members = members_[static_cast<std::size_t>(cls)];
  scratch_.clear();
  for (const int a : members) scratch_.push_back(q[a]);
  return members[static_cast<std::size_t>(epsilon_greedy(scratch_.data(), static_cast<int>(members.size())))];
}

int TabularLearner::greedy_of_class(const double* actions_q, int cls) const {
  const auto& members = members_[static_cast<std::size_t>(cls)];
  if (actions_q == nullptr) return members.front();  // an unvisited row is all zeros
  int best = members.front();
  for (const int a : members) {
    if (actions_q[a] < actions_q[best]) best = a;
  }
  return best;
}

int TabularLearner::greedy(int robot, int state) const {
  check(robot, state);
  const double* q = find_row(robot, state);
  if (!members_.empty()) {
    const double* c = class_values_.data() + static_cast<std::size_t>(robot) * members_.size();
    return greedy_of_class(q, static_cast<int>(std::min_element(c, c + members_.size()) - c));
  }
  if (q == nullptr) return 0;  // an unvisited row is all zeros
  return static_cast<int>(std::min_element(q, q + n_actions_) - q);
}

int TabularLearner::greedy_member(int robot, int cls) const {
  check(robot, 0);
  require(cls >= 0 && cls < class_count(), "greedy_member needs a class of a learner with classes");
  return greedy_of_class(find_row(robot, 0), cls);
}

std::vector<double> TabularLearner::class_q(int robot) const {
  check(robot, 0);
  require(!members_.empty(), "class_q needs a learner with classes");
  const double* c = class_values_.data() + static_cast<std::size_t>(robot) * members_.size();
  return {c, c + members_.size()};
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
