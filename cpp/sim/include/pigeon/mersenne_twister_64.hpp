// The 64-bit Mersenne twister (MT19937-64): the words std::mt19937_64 gives for a seed, bit for bit,
// with the state regenerated 312 words at a time in two-lane vectors.
#pragma once

#include <cstdint>
#include <cstring>

namespace pigeon {

// Two 64-bit words in one vector (the GCC/Clang vector extension): each operation acts on each lane.
typedef std::uint64_t WordPair __attribute__((vector_size(16)));

class MersenneTwister64 {
 public:
  using result_type = std::uint64_t;
  static constexpr int kStateWords = 312;

  explicit MersenneTwister64(std::uint64_t seed) noexcept;
  static constexpr result_type min() { return 0; }
  static constexpr result_type max() { return ~result_type{0}; }
  result_type operator()() noexcept {
    if (next_ == kStateWords) regenerate();
    return tempered(state_[next_++]);
  }
  // The next two words, in lanes 0 and 1: what two calls give, tempered two at a time.
  WordPair next_two() noexcept {
    if (next_ + 2 > kStateWords) {
      const result_type first = (*this)();
      return WordPair{first, (*this)()};
    }
    WordPair words;
    std::memcpy(&words, state_ + next_, sizeof words);
    next_ += 2;
    return tempered(words);
  }

 private:
  template <typename Word>
  static Word tempered(Word z) noexcept {
    z ^= (z >> 29) & 0x5555555555555555u;
    z ^= (z << 17) & 0x71d67fffeda60000u;
    z ^= (z << 37) & 0xfff7eee000000000u;
    return z ^ (z >> 43);
  }
  void regenerate() noexcept;

  alignas(16) std::uint64_t state_[kStateWords];
  int next_ = kStateWords;
};

}  // namespace pigeon
