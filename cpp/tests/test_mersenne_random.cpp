// MersenneRandom against numbers printed by CPython 3.11's random module (random.Random(seed).random() and
// .randrange(n)), for seeds of one and two 32-bit words: any difference in seeding, tempering, the 53-bit
// double or the rejection loop shows in the first draws.
#include "mersenne_random.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <stdexcept>
#include <vector>

namespace ei {
namespace {

struct Expected {
  std::uint64_t seed;
  double first_three[3];
  std::uint64_t then_randrange[8];  // for n = 1, 2, 3, 7, 16, 64, 1000, 2^31 + 5, in that order
};

TEST(MersenneRandom, DrawsAsCPythonsRandom) {
  const std::vector<Expected> cases{
      {0, {0.8444218515250481, 0.7579544029403025, 0.420571580830845}, {0, 1, 1, 6, 9, 61, 366, 938204377}},
      {5, {0.6229016948897019, 0.7417869892607294, 0.7951935655656966}, {0, 1, 0, 5, 1, 20, 115, 1596840319}},
      {4294967303ULL,
       {0.22550888929893187, 0.35860096918797, 0.7992331241239754},
       {0, 0, 0, 4, 11, 10, 439, 1121214678}},
      {9223372036854775807ULL,
       {0.3166448820870279, 0.631259308253863, 0.8035542479972343},
       {0, 0, 1, 6, 8, 21, 724, 1546769679}},
  };
  const std::uint64_t ranges[8] = {1, 2, 3, 7, 16, 64, 1000, (std::uint64_t{1} << 31) + 5};
  for (const auto& c : cases) {
    MersenneRandom r(c.seed);
    for (const double expected : c.first_three) EXPECT_EQ(r.uniform(), expected) << "seed " << c.seed;
    for (int k = 0; k < 8; ++k) EXPECT_EQ(r.index(ranges[k]), c.then_randrange[k]) << "seed " << c.seed << ", n " << ranges[k];
  }
}

TEST(MersenneRandom, KeepsStepAcrossRefills) {
  MersenneRandom r(12345);
  double last = 0.0;
  for (int i = 0; i < 1000; ++i) last = r.uniform();  // 2 000 outputs: three refills of the 624 words
  EXPECT_EQ(last, 0.9766427630034175);
}

TEST(MersenneRandom, RefusesEmptyAndWideRanges) {
  MersenneRandom r(1);
  EXPECT_THROW(r.index(0), std::invalid_argument);
  EXPECT_THROW(r.index(std::uint64_t{1} << 32), std::invalid_argument);
}

}  // namespace
}  // namespace ei
