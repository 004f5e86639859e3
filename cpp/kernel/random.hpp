// The kernel's own seeded generator. std:: distributions differ between standard libraries, so every
// draw is made here from raw 64-bit output: a seed gives the same run on every platform.
#pragma once

#include <cstdint>

namespace ei {

/// xoshiro256** seeded through splitmix64.
class Random {
 public:
  explicit Random(std::uint64_t seed = 0);

  /// Next raw 64-bit output.
  std::uint64_t next_u64();
  /// Uniform double in [0, 1) with 53 random bits.
  double uniform();
  /// Uniform double in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// True with probability p (p outside [0, 1] behaves as the nearest bound).
  bool bernoulli(double p) { return uniform() < p; }
  /// Uniform integer in [0, n), unbiased (rejection of the top partial block); n must be > 0.
  std::uint64_t index(std::uint64_t n);

 private:
  std::uint64_t state_[4];
};

}  // namespace ei
