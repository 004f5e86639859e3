#include "random.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace ei {
namespace {

// Golden outputs of xoshiro256** seeded through splitmix64, computed independently (Python, from the published
// algorithms). A change here changes every seeded run.
TEST(Random, KnownOutputs) {
  Random zero(0);
  EXPECT_EQ(zero.next_u64(), 0x99ec5f36cb75f2b4ULL);
  EXPECT_EQ(zero.next_u64(), 0xbf6e1f784956452aULL);
  EXPECT_EQ(zero.next_u64(), 0x1a5f849d4933e6e0ULL);
  Random answer(42);
  EXPECT_EQ(answer.next_u64(), 0x15780b2e0c2ec716ULL);
  EXPECT_DOUBLE_EQ(Random(42).uniform(), 0x15780b2e0c2ec716ULL / 2048 * 0x1.0p-53);
}

TEST(Random, SameSeedSameSequence) {
  Random a(12345), b(12345);
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(a.next_u64(), b.next_u64()) << "draw " << i;
}

TEST(Random, DifferentSeedsDiffer) {
  Random a(1), b(2);
  int same = 0;
  for (int i = 0; i < 1000; ++i) same += a.next_u64() == b.next_u64();
  EXPECT_EQ(same, 0);
}

TEST(Random, UniformIsInUnitIntervalWithMeanOneHalf) {
  Random rng(7);
  const int n = 1000000;
  double sum = 0.0, lowest = 1.0, highest = 0.0;
  int below_tenth = 0;
  for (int i = 0; i < n; ++i) {
    const double u = rng.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    lowest = std::min(lowest, u);
    highest = std::max(highest, u);
    below_tenth += u < 0.1;
  }
  // The mean of 1e6 uniforms has standard deviation 0.000289; 0.002 is about 7 of them.
  EXPECT_NEAR(sum / n, 0.5, 0.002);
  EXPECT_LT(lowest, 1e-4);
  EXPECT_GT(highest, 1.0 - 1e-4);
  EXPECT_NEAR(below_tenth / double(n), 0.1, 0.002);  // sd 0.0003
}

TEST(Random, UniformRangeAndBernoulli) {
  Random rng(8);
  int hits = 0;
  for (int i = 0; i < 100000; ++i) {
    const double x = rng.uniform(-3.0, 5.0);
    ASSERT_GE(x, -3.0);
    ASSERT_LT(x, 5.0);
    EXPECT_FALSE(rng.bernoulli(0.0));
    EXPECT_TRUE(rng.bernoulli(1.0));
    EXPECT_FALSE(rng.bernoulli(-0.5));
    EXPECT_TRUE(rng.bernoulli(1.5));
    hits += rng.bernoulli(0.3);
  }
  EXPECT_NEAR(hits / 100000.0, 0.3, 0.007);  // sd 0.00145
}

}  // namespace
}  // namespace ei
