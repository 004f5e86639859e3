// The kernel-resident tabular learner: hand-computed Q update sequences of both rules, the EI cost's edge
// cases, epsilon-greedy frequencies and tie-breaks within statistical bounds, the exact draw structure the
// Python learners share (epsilon_greedy.py), the state features, and the fleet hook: a run decided by the
// installed learner equals one stopped at every conflict and decided outside with the same learner.
#include "fleet.hpp"
#include "random.hpp"
#include "state_features.hpp"
#include "tabular_learner.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace ei {
namespace {

// Within k binomial standard deviations of n p.
void expect_frequency(int count, int n, double p, const char* what, double k = 5.0) {
  const double sd = std::sqrt(n * p * (1.0 - p));
  EXPECT_NEAR(count, n * p, k * sd + 1e-9) << what;
}

// ------------------------------------------------------------------ EI cost

TEST(EffectivenessIndex, PaperExamplesAndEdgeCases) {
  EXPECT_DOUBLE_EQ(effectiveness_index(0.001, 0.001), 0.5);  // paper: 1 ms coordinating, 1 ms on task
  EXPECT_DOUBLE_EQ(effectiveness_index(5.0, 20.0), 0.2);     // paper: 5 s, then 20 s
  EXPECT_EQ(effectiveness_index(0.0, 0.0), 1.0);              // bought no task time at all: the worst
  EXPECT_EQ(effectiveness_index(0.0, 3.0), 0.0);              // instant answer, long passive: the best
  EXPECT_EQ(effectiveness_index(3.0, 0.0), 1.0);
  EXPECT_THROW(effectiveness_index(-1e-9, 1.0), std::logic_error);
  EXPECT_THROW(effectiveness_index(1.0, -1.0), std::logic_error);
  EXPECT_THROW(effectiveness_index(std::nan(""), 1.0), std::logic_error);
}

// ------------------------------------------------------------------ learning rules

TEST(TabularLearner, StatelessUpdateSequence) {
  TabularLearner q(LearnerParams{0.5, 0.0, 0.0, false, {}, false}, 2, 1, 3, 0);
  q.update(0, 1, 0.8, 0, 0);  // 0 + 0.5 (0.8 - 0) = 0.4
  q.update(0, 1, 0.2, 0, 0);  // 0.4 + 0.5 (0.2 - 0.4) = 0.3
  q.update(0, 1, 1.0, 0, 0);  // 0.3 + 0.5 (1 - 0.3) = 0.65
  q.update(0, 2, 0.1, 0, 0);  // 0.05
  EXPECT_EQ(q.q_row(0, 0), (std::vector<double>{0.0, 0.65, 0.05}));
  EXPECT_EQ(q.q_row(1, 0), (std::vector<double>{0.0, 0.0, 0.0})) << "robots learn independently";
  TabularLearner slow(LearnerParams{0.1, 0.0, 0.7, false, {}, false}, 1, 1, 1, 0);
  slow.update(0, 0, 1.0, 0, 0);  // gamma is ignored by the stateless rule
  EXPECT_DOUBLE_EQ(slow.q_row(0, 0)[0], 0.1);
}

TEST(TabularLearner, MultistateUpdateSequence) {
  TabularLearner q(LearnerParams{0.5, 0.0, 0.7, true, {}, false}, 1, 2, 2, 0);
  q.update(0, 0, 1.0, 0, 1);  // Q(1) = [0 0]: target 1, Q(0,0) = 0.5
  EXPECT_DOUBLE_EQ(q.q_row(0, 0)[0], 0.5);
  q.update(0, 0, 0.6, 1, 0);  // min Q(0) = 0: target 0.6, Q(1,0) = 0.3
  q.update(0, 1, 0.4, 1, 0);  // min Q(0) = 0: Q(1,1) = 0.2
  q.update(0, 1, 0.1, 0, 1);  // min Q(1) = 0.2: target 0.1 + 0.14 = 0.24, Q(0,1) = 0.12
  EXPECT_DOUBLE_EQ(q.q_row(0, 1)[0], 0.3);
  EXPECT_DOUBLE_EQ(q.q_row(0, 1)[1], 0.2);
  EXPECT_DOUBLE_EQ(q.q_row(0, 0)[1], 0.12);
  // s' == s: the bootstrap reads the row before this update: min(0.5, 0.12) = 0.12, target 0.084,
  // Q(0,0) = 0.5 + 0.5 (0.084 - 0.5) = 0.292.
  q.update(0, 0, 0.0, 0, 0);
  EXPECT_DOUBLE_EQ(q.q_row(0, 0)[0], 0.292);
}

TEST(TabularLearner, RowsExistOnlyOnceVisitedAndGreedyIsFirstOnTies) {
  TabularLearner q(LearnerParams{0.5, 0.0, 0.7, true, {}, false}, 1, 40, 3, 0);
  EXPECT_TRUE(q.visited_states(0).empty());
  EXPECT_EQ(q.greedy(0, 7), 0);
  q.update(0, 0, 1.0, 12, 30);  // visits 12 and 30
  q.choose(0, 5);
  EXPECT_EQ(q.visited_states(0), (std::vector<int>{5, 12, 30}));
  EXPECT_EQ(q.greedy(0, 12), 1) << "first of the tied zeros";
  q.update(0, 1, 0.2, 12, 30);
  EXPECT_EQ(q.greedy(0, 12), 2);
  EXPECT_THROW(q.choose(0, 40), std::invalid_argument);
  EXPECT_THROW(q.choose(1, 0), std::invalid_argument);
  EXPECT_THROW(TabularLearner(LearnerParams{1.5, 0.1, 0.0, false, {}, false}, 1, 1, 1, 0), std::invalid_argument);
  EXPECT_THROW(TabularLearner(LearnerParams{0.5, 0.1, 0.0, false, {}, false}, 1, 1, 0, 0), std::invalid_argument);
}

TEST(TabularLearner, DecideSkipsTheFirstUpdateThenLearnsThePreviousChoicesEi) {
  TabularLearner q(LearnerParams{0.5, 0.0, 0.0, false, {}, false}, 2, 1, 2, 3);
  const int first = q.decide(0, 0, 123.0, 456.0);  // intervals before any conflict are ignored
  EXPECT_EQ(q.q_row(0, 0), (std::vector<double>{0.0, 0.0}));
  const int second = q.decide(0, 0, 1.0, 3.0);  // EI 0.25 for `first`: Q = 0.125
  EXPECT_DOUBLE_EQ(q.q_row(0, 0)[first], 0.125);
  EXPECT_EQ(second, 1 - first) << "epsilon 0: the untried action (Q 0) is the smallest";
  q.decide(0, 0, 0.0, 0.0);  // EI 1 for `second`: Q = 0.5
  EXPECT_DOUBLE_EQ(q.q_row(0, 0)[second], 0.5);
  EXPECT_EQ(q.q_row(1, 0), (std::vector<double>{0.0, 0.0}));
}

// ------------------------------------------------------------------ epsilon-greedy

TEST(TabularLearner, EpsilonGreedyFrequencies) {
  TabularLearner q(LearnerParams{1.0, 0.3, 0.0, false, {}, false}, 1, 1, 3, 11);
  q.update(0, 0, 0.5, 0, 0);
  q.update(0, 1, 0.1, 0, 0);
  q.update(0, 2, 0.9, 0, 0);
  const int n = 200000;
  int counts[3] = {0, 0, 0};
  for (int i = 0; i < n; ++i) ++counts[q.choose(0, 0)];
  expect_frequency(counts[1], n, 0.7 + 0.3 / 3, "greedy action");
  expect_frequency(counts[0], n, 0.1, "explored action 0");
  expect_frequency(counts[2], n, 0.1, "explored action 2");
}

TEST(TabularLearner, TiesAmongTheSmallestAreBrokenUniformly) {
  TabularLearner cold(LearnerParams{1.0, 0.0, 0.0, false, {}, false}, 1, 1, 4, 5);
  const int n = 100000;
  int counts[4] = {0, 0, 0, 0};
  for (int i = 0; i < n; ++i) ++counts[cold.choose(0, 0)];
  for (int a = 0; a < 4; ++a) expect_frequency(counts[a], n, 0.25, "all four tied");

  TabularLearner some(LearnerParams{1.0, 0.0, 0.0, false, {}, false}, 1, 1, 4, 6);
  some.update(0, 0, 0.3, 0, 0);
  some.update(0, 3, 0.3, 0, 0);
  int tied[4] = {0, 0, 0, 0};
  for (int i = 0; i < n; ++i) ++tied[some.choose(0, 0)];
  EXPECT_EQ(tied[0] + tied[3], 0);
  expect_frequency(tied[1], n, 0.5, "two tied at zero");
}

// The draw structure of epsilon_greedy.py, replayed on a generator with the same seed: one uniform against
// epsilon; exploring, one index over all actions; else one index over the tied minima only if there are
// several. Any extra or missing draw desynchronises the two streams within a few choices.
TEST(TabularLearner, DrawStructureMatchesThePythonReference) {
  const std::uint64_t seed = 2024;
  TabularLearner q(LearnerParams{0.5, 0.25, 0.0, false, {}, false}, 1, 1, 3, seed);
  Random replay(seed);
  std::vector<double> table(3, 0.0);
  for (int i = 0; i < 5000; ++i) {
    int expected;
    if (replay.uniform() < 0.25) {
      expected = static_cast<int>(replay.index(3));
    } else {
      const double smallest = std::min({table[0], table[1], table[2]});
      std::vector<int> best;
      for (int a = 0; a < 3; ++a)
        if (table[a] == smallest) best.push_back(a);
      expected = best.size() == 1 ? best[0] : best[replay.index(best.size())];
    }
    const int got = q.choose(0, 0);
    ASSERT_EQ(got, expected) << "choice " << i;
    // Costs that keep ties frequent: exact multiples of 1/4, often equal.
    const double cost = (i % 4) * 0.25;
    q.update(0, got, cost, 0, 0);
    table[static_cast<std::size_t>(got)] += 0.5 * (cost - table[static_cast<std::size_t>(got)]);
  }
}

// A state space too large for dense tables keeps rows in hash maps; both layouts must decide alike.
TEST(TabularLearner, SparseRowsDecideAsDenseOnes) {
  const LearnerParams params{0.5, 0.3, 0.7, true, {}, false};
  const int huge_states = 1 << 22;  // x 2 robots x 3 actions: far beyond the dense limit
  TabularLearner dense(params, 2, 64, 3, 11), sparse(params, 2, huge_states, 3, 11);
  Random scenario(5);
  for (int k = 0; k < 2000; ++k) {
    const int robot = static_cast<int>(scenario.index(2));
    const int state = static_cast<int>(scenario.index(64));
    const double active = scenario.uniform(), passive = scenario.uniform();
    ASSERT_EQ(dense.decide(robot, state, active, passive), sparse.decide(robot, state, active, passive)) << k;
  }
  for (int robot = 0; robot < 2; ++robot) {
    EXPECT_EQ(dense.visited_states(robot), sparse.visited_states(robot));
    for (int state : dense.visited_states(robot)) {
      EXPECT_EQ(dense.q_row(robot, state), sparse.q_row(robot, state));
      EXPECT_EQ(dense.greedy(robot, state), sparse.greedy(robot, state));
    }
  }
  EXPECT_EQ(sparse.q_row(0, huge_states - 1), std::vector<double>(3, 0.0));  // never visited
}

TEST(RandomIndex, InRangeUniformAndRejectsZero) {
  Random rng(9);
  const int n = 70000;
  int counts[7] = {0, 0, 0, 0, 0, 0, 0};
  for (int i = 0; i < n; ++i) {
    const auto k = rng.index(7);
    ASSERT_LT(k, 7u);
    ++counts[k];
  }
  for (int k = 0; k < 7; ++k) expect_frequency(counts[k], n, 1.0 / 7.0, "index(7)");
  EXPECT_EQ(rng.index(1), 0u);
  EXPECT_THROW(rng.index(0), std::invalid_argument);
}

// ------------------------------------------------------------------ classes (hierarchical_q)

LearnerParams with_classes(double rho, double epsilon, std::vector<int> classes) {
  LearnerParams p;
  p.rho = rho;
  p.epsilon = epsilon;
  p.classes = std::move(classes);
  return p;
}

TEST(HierarchicalLearner, OneCostUpdatesTheClassAndTheAction) {
  // Actions 0, 1 in class 0; actions 2, 3, 4 in class 1 (classes need not be contiguous in action order).
  TabularLearner q(with_classes(0.5, 0.0, {0, 1, 0, 1, 1}), 2, 1, 5, 0);
  ASSERT_EQ(q.class_count(), 2);
  q.update(0, 3, 0.75, 0, 0);  // class 1: 0.375; action 3: 0.375
  q.update(0, 4, 0.25, 0, 0);  // class 1: 0.375 + 0.5 (0.25 - 0.375) = 0.3125; action 4: 0.125
  q.update(0, 0, 0.5, 0, 0);   // class 0: 0.25; action 0: 0.25
  EXPECT_EQ(q.class_q(0), (std::vector<double>{0.25, 0.3125}));
  EXPECT_EQ(q.q_row(0, 0), (std::vector<double>{0.25, 0.0, 0.0, 0.375, 0.125}));
  EXPECT_EQ(q.class_q(1), (std::vector<double>{0.0, 0.0})) << "robots learn independently";
  // Greedy: class 0 (0.25 < 0.3125), then its member 2 (0.0 < 0.25).
  EXPECT_EQ(q.greedy(0, 0), 2);
  EXPECT_EQ(q.greedy_member(0, 1), 1);  // actions 1, 3, 4 hold 0.0, 0.375, 0.125
  q.update(0, 1, 1.0, 0, 0);            // class 1: 0.65625; action 1: 0.5
  EXPECT_EQ(q.greedy_member(0, 1), 4);
  EXPECT_EQ(q.class_q(0)[1], 0.65625);
  TabularLearner tied(with_classes(0.5, 0.0, {0, 0, 1}), 1, 1, 3, 0);
  EXPECT_EQ(tied.greedy(0, 0), 0) << "first on ties at both levels";
  EXPECT_EQ(q.greedy(1, 0), 0) << "an untouched robot: class 0's first member";
}

// The draw order of HierarchicalQ.choose: epsilon-greedy over the classes, then over the chosen class's
// members, each with epsilon_greedy_min's draws. Replayed on a generator with the same seed.
TEST(HierarchicalLearner, DrawStructureIsClassThenMember) {
  const std::uint64_t seed = 99;
  const std::vector<int> classes{0, 0, 1, 1, 1, 2};
  TabularLearner q(with_classes(0.5, 0.3, classes), 1, 1, 6, seed);
  Random replay(seed);
  const std::vector<std::vector<int>> members{{0, 1}, {2, 3, 4}, {5}};
  std::vector<double> class_q(3, 0.0), action_q(6, 0.0);
  auto pick = [&replay](const std::vector<double>& values) {
    if (replay.uniform() < 0.3) return static_cast<int>(replay.index(values.size()));
    const double smallest = *std::min_element(values.begin(), values.end());
    std::vector<int> ties;
    for (std::size_t k = 0; k < values.size(); ++k)
      if (values[k] == smallest) ties.push_back(static_cast<int>(k));
    return ties.size() == 1 ? ties.front() : ties[replay.index(ties.size())];
  };
  for (int i = 0; i < 5000; ++i) {
    const int cls = pick(class_q);
    std::vector<double> values;
    for (const int a : members[static_cast<std::size_t>(cls)]) values.push_back(action_q[static_cast<std::size_t>(a)]);
    const int expected = members[static_cast<std::size_t>(cls)][static_cast<std::size_t>(pick(values))];
    ASSERT_EQ(q.choose(0, 0), expected) << "choice " << i;
    const double cost = (i * 37 % 11) / 10.0;  // costs with ties and changes
    q.update(0, expected, cost, 0, 0);
    action_q[static_cast<std::size_t>(expected)] += 0.5 * (cost - action_q[static_cast<std::size_t>(expected)]);
    class_q[static_cast<std::size_t>(cls)] += 0.5 * (cost - class_q[static_cast<std::size_t>(cls)]);
  }
  EXPECT_EQ(q.q_row(0, 0), action_q);
  EXPECT_EQ(q.class_q(0), class_q);
}

TEST(HierarchicalLearner, RefusesClassesThatDoNotFit) {
  EXPECT_THROW(TabularLearner(with_classes(0.5, 0.1, {0, 1}), 1, 1, 3, 0), std::invalid_argument);  // 2 for 3 actions
  EXPECT_THROW(TabularLearner(with_classes(0.5, 0.1, {0, 2, 2}), 1, 1, 3, 0), std::invalid_argument);  // class 1 empty
  EXPECT_THROW(TabularLearner(with_classes(0.5, 0.1, {0, -1, 0}), 1, 1, 3, 0), std::invalid_argument);
  EXPECT_THROW(TabularLearner(with_classes(0.5, 0.1, {0, 1, 0}), 1, 4, 3, 0), std::invalid_argument);  // states
  LearnerParams multistate = with_classes(0.5, 0.1, {0, 1, 0});
  multistate.multistate = true;
  EXPECT_THROW(TabularLearner(multistate, 1, 1, 3, 0), std::invalid_argument);
  TabularLearner flat(LearnerParams{}, 1, 1, 3, 0);
  EXPECT_THROW(flat.class_q(0), std::invalid_argument);
  EXPECT_THROW(flat.greedy_member(0, 0), std::invalid_argument);
}

// ------------------------------------------------------------------ state features

TEST(StateFeatures, PositionCellsAreClampedToTheMap) {
  const auto f = StateFeature::position(10, 4, 200.0, 100.0);
  EXPECT_EQ(f.size(), 40);
  EXPECT_EQ(f.value({0.0, 0.0}, 0.0, 0), 0);
  EXPECT_EQ(f.value({19.999, 24.999}, 0.0, 0), 0);
  EXPECT_EQ(f.value({20.0, 25.0}, 0.0, 0), 11);  // column 1, row 1
  EXPECT_EQ(f.value({200.0, 100.0}, 0.0, 0), 39) << "the far edges clamp into the last cell";
  EXPECT_EQ(f.value({-5.0, -0.5}, 0.0, 0), 0);
  EXPECT_THROW(StateFeature::position(0, 4, 200.0, 100.0), std::invalid_argument);
}

TEST(StateFeatures, HeadingBinsStartAtMinusPi) {
  const auto f = StateFeature::heading(4);
  EXPECT_EQ(f.value({0, 0}, -M_PI, 0), 0);
  EXPECT_EQ(f.value({0, 0}, -M_PI / 2, 0), 1);
  EXPECT_EQ(f.value({0, 0}, 0.0, 0), 2);
  EXPECT_EQ(f.value({0, 0}, M_PI - 1e-9, 0), 3);
  EXPECT_EQ(f.value({0, 0}, M_PI, 0), 0) << "pi wraps to -pi";
  EXPECT_EQ(f.value({0, 0}, 3 * M_PI / 2 + 0.1, 0), 1) << "headings outside (-pi, pi] wrap like Python's %";
  EXPECT_EQ(f.value({0, 0}, -5 * M_PI / 2 + 0.1, 0), 1);
}

TEST(StateFeatures, MixedRadixInConfiguredOrder) {
  const std::vector<StateFeature> features{StateFeature::position(10, 4, 200.0, 100.0), StateFeature::heading(40),
                                           StateFeature::task(4)};
  EXPECT_EQ(state_count(features), 6400);
  // cell 11, heading bin 20 (heading 0), task 3: (11 * 40 + 20) * 4 + 3
  EXPECT_EQ(combined_state(features, {20.0, 25.0}, 0.0, 3), (11 * 40 + 20) * 4 + 3);
  EXPECT_EQ(combined_state({}, {20.0, 25.0}, 0.0, 3), 0);
  EXPECT_EQ(state_count({}), 1);
}

// ------------------------------------------------------------------ the fleet hook

Fleet crossing_fleet() {
  Centres rc(4, 2);
  rc << 100.0, 100.0, 103.0, 180.0, 60.0, 140.0, 140.0, 143.0;
  const Radii rr = Radii::Constant(4, 4.0);
  const Centres bc(0, 2);
  const Radii br(0);
  Fleet f(FleetParams{}, rc, rr, bc, br);
  return f;
}

void start_moving(Fleet& f) {
  f.move_to(0, Vec2(100.0, 180.0));
  f.move_to(1, Vec2(103.0, 100.0));
  f.move_to(2, Vec2(140.0, 140.0));
  f.move_to(3, Vec2(60.0, 143.0));
}

const std::vector<std::array<Reflex, 2>> kActions{
    {Reflex{ReflexKind::kEvade, 0.25}, Reflex{ReflexKind::kEvade, 0.0}},
    {Reflex{ReflexKind::kDriveRelative, 0.2, 50.0, M_PI, 0.5}, Reflex{ReflexKind::kDriveRelative, 0.2, 50.0, M_PI, 0.5}},
    {Reflex{ReflexKind::kHold, 0.1}, Reflex{ReflexKind::kHold, 0.1}},
};

TEST(FleetLearner, DecidesInTheKernelAsTheCallerWouldHave) {
  const LearnerParams params{0.5, 0.2, 0.7, true, {}, false};
  const std::vector<StateFeature> features{StateFeature::position(10, 4, 200.0, 200.0), StateFeature::heading(8)};
  // Kernel-decided: only arrivals stop the stepper.
  Fleet kernel = crossing_fleet();
  kernel.install_learner(params, features, kActions, 77);
  start_moving(kernel);
  while (const auto event = kernel.advance(60.0)) EXPECT_EQ(event->kind, EventKind::kArrived);
  const auto kernel_log = kernel.drain_log();

  // Caller-decided: every conflict stops; the same learner rules, seed and reflexes are applied from outside.
  Fleet outside = crossing_fleet();
  TabularLearner learner(params, 4, state_count(features), 3, 77);
  std::vector<double> previous_conflict(4, 0.0);
  start_moving(outside);
  while (const auto event = outside.advance(60.0)) {
    if (event->kind == EventKind::kArrived) continue;
    const int r = event->robot;
    const double resumed = outside.last_resume_time()[r];
    const int state = combined_state(features, outside.positions().row(r).transpose(), outside.headings()[r], 0);
    const int action = learner.decide(r, state, resumed - previous_conflict[r], event->time - resumed);
    previous_conflict[r] = event->time;
    outside.apply_reflex_now(r, kActions[static_cast<std::size_t>(action)][event->kind == EventKind::kConflict ? 0 : 1],
                             Obstacle{event->other_kind, event->other, 0.0});
  }
  const auto outside_log = outside.drain_log();

  ASSERT_EQ(kernel_log.size(), outside_log.size());
  int decisions = 0;
  for (std::size_t k = 0; k < kernel_log.size(); ++k) {
    const Event& a = kernel_log[k];
    const Event& b = outside_log[k];
    ASSERT_EQ(a.time, b.time) << "event " << k;
    ASSERT_EQ(a.robot, b.robot) << "event " << k;
    ASSERT_EQ(a.kind, b.kind) << "event " << k;
    const bool decision = a.kind == EventKind::kConflict || a.kind == EventKind::kBlocked;
    if (decision) {
      ++decisions;
      EXPECT_GE(a.action, 0);
      EXPECT_LT(a.action, 3);
    } else {
      EXPECT_EQ(a.action, -1);
    }
    EXPECT_EQ(b.action, -1) << "an event the caller decided carries no kernel action";
  }
  EXPECT_GT(decisions, 5);
  for (int r = 0; r < 4; ++r) {
    EXPECT_EQ(kernel.positions().row(r), outside.positions().row(r));
    ASSERT_EQ(kernel.learner()->visited_states(r), learner.visited_states(r));
    for (const int s : learner.visited_states(r)) EXPECT_EQ(kernel.learner()->q_row(r, s), learner.q_row(r, s));
  }
}

TEST(FleetLearner, RejectsActionsWithoutReflexesAndTaskStatesOutOfRange) {
  Fleet f = crossing_fleet();
  EXPECT_EQ(f.learner(), nullptr);
  EXPECT_THROW(f.install_learner(LearnerParams{}, {}, {}, 0), std::invalid_argument);
  EXPECT_THROW(f.install_learner(LearnerParams{}, {}, {{Reflex{ReflexKind::kHold, 0.1}, Reflex{}}}, 0),
               std::invalid_argument);
  f.install_learner(LearnerParams{}, {StateFeature::task(4)}, {{Reflex{ReflexKind::kHold, 0.1}, Reflex{ReflexKind::kHold, 0.1}}},
                    0);
  ASSERT_NE(f.learner(), nullptr);
  EXPECT_EQ(f.learner()->state_count(), 4);
  f.set_task_state(0, 3);
  EXPECT_THROW(f.set_task_state(0, 4), std::invalid_argument);
  EXPECT_THROW(f.set_task_state(0, -1), std::invalid_argument);
}

}  // namespace
}  // namespace ei
