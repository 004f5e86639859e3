#include "mersenne_random.hpp"

#include <algorithm>
#include <stdexcept>
#include <vector>

namespace ei {
namespace {

constexpr int kShift = 397;
constexpr std::uint32_t kTwist = 0x9908b0dfU;

int bit_length(std::uint64_t n) {
  int bits = 0;
  for (; n != 0; n >>= 1) ++bits;
  return bits;
}

}  // namespace

void MersenneRandom::reseed_words(std::uint32_t value) {
  words_[0] = value;
  for (std::uint32_t i = 1; i < kWords; ++i) {
    const std::uint32_t previous = words_[i - 1];
    words_[i] = 1812433253U * (previous ^ (previous >> 30)) + i;
  }
}

MersenneRandom::MersenneRandom(std::uint64_t seed) {
  // The seed's 32-bit words, least significant first; zero is one word.
  std::vector<std::uint32_t> key{static_cast<std::uint32_t>(seed)};
  if ((seed >> 32) != 0) key.push_back(static_cast<std::uint32_t>(seed >> 32));
  reseed_words(19650218U);
  std::uint32_t i = 1;
  std::size_t j = 0;
  const auto wrap = [this, &i] {
    if (++i >= kWords) {
      words_[0] = words_[kWords - 1];
      i = 1;
    }
  };
  for (std::size_t k = std::max<std::size_t>(kWords, key.size()); k > 0; --k) {
    const std::uint32_t previous = words_[i - 1];
    words_[i] = (words_[i] ^ ((previous ^ (previous >> 30)) * 1664525U)) + key[j] + static_cast<std::uint32_t>(j);
    wrap();
    if (++j >= key.size()) j = 0;
  }
  for (int k = kWords - 1; k > 0; --k) {
    const std::uint32_t previous = words_[i - 1];
    words_[i] = (words_[i] ^ ((previous ^ (previous >> 30)) * 1566083941U)) - i;
    wrap();
  }
  words_[0] = 0x80000000U;  // a non-zero state whatever the key
  next_ = kWords;
}

void MersenneRandom::refill() {
  for (int k = 0; k < kWords; ++k) {
    const std::uint32_t joined = (words_[k] & 0x80000000U) | (words_[(k + 1) % kWords] & 0x7fffffffU);
    words_[k] = words_[(k + kShift) % kWords] ^ (joined >> 1) ^ ((joined & 1U) != 0 ? kTwist : 0U);
  }
  next_ = 0;
}

std::uint32_t MersenneRandom::next_u32() {
  if (next_ >= kWords) refill();
  std::uint32_t y = words_[next_++];
  y ^= y >> 11;
  y ^= (y << 7) & 0x9d2c5680U;
  y ^= (y << 15) & 0xefc60000U;
  y ^= y >> 18;
  return y;
}

double MersenneRandom::uniform() {
  const double high = static_cast<double>(next_u32() >> 5);
  const double low = static_cast<double>(next_u32() >> 6);
  return (high * 67108864.0 + low) * (1.0 / 9007199254740992.0);
}

std::uint64_t MersenneRandom::index(std::uint64_t n) {
  if (n == 0 || (n >> 32) != 0) throw std::invalid_argument("MersenneRandom::index needs 0 < n < 2^32");
  const int bits = bit_length(n);
  std::uint64_t value = next_u32() >> (32 - bits);
  while (value >= n) value = next_u32() >> (32 - bits);
  return value;
}

}  // namespace ei
