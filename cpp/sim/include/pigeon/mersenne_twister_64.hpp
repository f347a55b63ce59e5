// The 64-bit Mersenne twister (MT19937-64): the words std::mt19937_64 gives for a seed, bit for bit,
// with the state regenerated and tempered 312 words at a time in two-lane vectors.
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
    return tempered_[next_++];
  }

 private:
  void regenerate() noexcept;

  alignas(16) std::uint64_t state_[kStateWords];
  alignas(16) std::uint64_t tempered_[kStateWords];
  int next_ = kStateWords;
};

}  // namespace pigeon
