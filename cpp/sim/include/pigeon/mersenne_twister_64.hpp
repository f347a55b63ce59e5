// The 64-bit Mersenne twister (MT19937-64): the words std::mt19937_64 gives for a seed, bit for bit,
// with the state regenerated 312 words at a time in two-lane vectors.
#pragma once

#include <cstdint>

namespace pigeon {

class MersenneTwister64 {
 public:
  using result_type = std::uint64_t;
  static constexpr int kStateWords = 312;

  explicit MersenneTwister64(std::uint64_t seed) noexcept;
  static constexpr result_type min() { return 0; }
  static constexpr result_type max() { return ~result_type{0}; }
  result_type operator()() noexcept {
    if (next_ == kStateWords) regenerate();
    result_type z = state_[next_++];
    z ^= (z >> 29) & 0x5555555555555555u;
    z ^= (z << 17) & 0x71d67fffeda60000u;
    z ^= (z << 37) & 0xfff7eee000000000u;
    return z ^ (z >> 43);
  }

 private:
  void regenerate() noexcept;

  alignas(16) std::uint64_t state_[kStateWords];
  int next_ = kStateWords;
};

}  // namespace pigeon
