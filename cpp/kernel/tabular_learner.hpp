// Tabular Q-learning with the Effectiveness Index cost, resident in the kernel (paper sections 3 and 4.3).
//
// The reference implementations are the Python learners stateless_q and multistate_q
// (plugins/ei_plugins/learners); this class repeats them operation for operation, draw for draw, so that a
// run decided here is identical to one decided in Python with the same random stream (ei::Random):
//   * one table per robot, a row per state (created, at 0, on first visit), a column per action;
//   * stateless: Q(a) <- Q(a) + rho (R - Q(a)); multistate: Q(s,a) <- Q(s,a) + rho (R + gamma min_a' Q(s',a')
//     - Q(s,a)); R is a cost (lower is better), so every choice is an argmin;
//   * epsilon-greedy on the smallest Q: one uniform draw against epsilon; exploring, one index draw; else the
//     tied minima, and only if there are several, one draw among them.
// With action classes (hierarchical_q, paper section 4.2.2; stateless only) a robot keeps a class row beside
// its action row: the choice is epsilon-greedy over the classes, then epsilon-greedy over the chosen class's
// members (in action order), and one cost updates both the class's Q and the action's.
#pragma once

#include "mersenne_random.hpp"
#include "random.hpp"

#include <cstdint>
#include <unordered_map>
#include <vector>

namespace ei {

struct LearnerParams {
  double rho = 0.5;      ///< learning rate in [0, 1]
  double epsilon = 0.1;  ///< exploration probability in [0, 1]
  double gamma = 0.0;    ///< discount in [0, 1]; multistate only
  bool multistate = false;
  /// Per action its class index (0 .. classes-1, each used); empty for a flat learner.
  std::vector<int> classes;
  /// Draw from CPython's random.Random stream (MersenneRandom) instead of the kernel's Random: the stream
  /// the Python learner itself draws from, so that both paths choose alike.
  bool mersenne = false;
};

/// EI = active / (active + passive), and 1 when both are 0 (the answer bought no task time); seconds >= 0.
double effectiveness_index(double active_s, double passive_s);

class TabularLearner {
 public:
  /// Throws std::invalid_argument on rates outside [0, 1] or non-positive sizes.
  TabularLearner(const LearnerParams& params, int n_robots, int n_states, int n_actions, std::uint64_t seed);

  /// One conflict of `robot` in `state`: learn what its previous action cost (the EI of the given intervals;
  /// skipped at the robot's first conflict), then choose this conflict's action.
  int decide(int robot, int state, double active_s, double passive_s);

  /// The learning rule for one cost (`next_state` is used by the multistate rule only).
  void update(int robot, int action, double cost, int state, int next_state);
  /// Epsilon-greedy choice on the smallest Q of `state`.
  int choose(int robot, int state);
  /// The smallest Q of `state`, first on ties, without drawing (telemetry); with classes, the best class's
  /// best member.
  int greedy(int robot, int state) const;
  /// With classes: the best member of class `cls` (first on ties), without drawing (telemetry).
  int greedy_member(int robot, int cls) const;
  /// With classes: a robot's class Q values (zeros before its first choice).
  std::vector<double> class_q(int robot) const;
  int class_count() const { return static_cast<int>(members_.size()); }

  /// Q values of one row (zeros for a state never visited); states visited so far, ascending.
  std::vector<double> q_row(int robot, int state) const;
  std::vector<int> visited_states(int robot) const;

  int robot_count() const { return static_cast<int>(rows_.size()); }
  int state_count() const { return n_states_; }
  int action_count() const { return n_actions_; }
  const LearnerParams& params() const { return params_; }

 private:
  void check(int robot, int state) const;
  double* row(int robot, int state);  // created at 0 on first visit
  std::size_t dense_row(int robot, int state) const;
  const double* find_row(int robot, int state) const;
  double draw_uniform() { return params_.mersenne ? mersenne_.uniform() : random_.uniform(); }
  std::uint64_t draw_index(std::uint64_t n) { return params_.mersenne ? mersenne_.index(n) : random_.index(n); }
  // Epsilon-greedy on the smallest of n values: the position chosen, 0 .. n-1.
  int epsilon_greedy(const double* q, int n);
  int greedy_of_class(const double* actions_q, int cls) const;

  LearnerParams params_;
  int n_states_, n_actions_;
  Random random_;
  MersenneRandom mersenne_;  // seeded alike; used instead of random_ with params.mersenne
  // Small tables (the paper's: 40 positions x a handful of actions x 100 robots) are dense, so a decision
  // costs no hashing; visited_ marks the rows the Python learner would have created. Large state spaces
  // (position x heading x task at 1000 robots) keep rows only once visited: per robot, state -> offset of its
  // row in values_.
  static constexpr std::size_t kDenseValues = std::size_t{1} << 21;  // 16 MB of doubles
  bool dense_ = false;
  std::vector<std::uint8_t> visited_;
  std::vector<std::unordered_map<int, std::size_t>> rows_;
  std::vector<double> values_;
  std::vector<int> previous_action_, previous_state_;  // -1: no conflict yet
  std::vector<int> ties_;
  std::vector<std::vector<int>> members_;  // with classes: per class its actions, in action order
  std::vector<double> class_values_;       // with classes: robot-major rows of class Q values
  std::vector<double> scratch_;            // one class's member values, gathered for the choice
};

}  // namespace ei
