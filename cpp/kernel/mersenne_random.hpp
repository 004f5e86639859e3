// CPython's `random.Random` stream, so that a learner written against the standard library's generator can be
// run by the kernel draw for draw (hierarchical_q, and any outside learner that keeps `random.Random`).
//
// The generator is MT19937 (Matsumoto and Nishimura, 1998); CPython seeds it from a non-negative integer by
// the generator's array initialisation over the integer's 32-bit words, least significant first. Its
// `random()` joins 27 and 26 bits of two outputs into a 53-bit double, and `randrange(n)` draws
// `n.bit_length()` bits (the top bits of one output) until the value is below n.
#pragma once

#include <array>
#include <cstdint>

namespace ei {

class MersenneRandom {
 public:
  /// The stream of `random.Random(seed)`.
  explicit MersenneRandom(std::uint64_t seed);

  /// Next 32-bit output.
  std::uint32_t next_u32();
  /// `random.Random.random()`: uniform in [0, 1) with 53 random bits.
  double uniform();
  /// `random.Random.randrange(n)` for 0 < n < 2^32 (throws std::invalid_argument otherwise).
  std::uint64_t index(std::uint64_t n);

 private:
  static constexpr int kWords = 624;
  void reseed_words(std::uint32_t value);
  void refill();

  std::array<std::uint32_t, kWords> words_{};
  int next_ = kWords;
};

}  // namespace ei
