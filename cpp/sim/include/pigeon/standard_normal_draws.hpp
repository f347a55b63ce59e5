// Standard normal draws from a seeded 64-bit Mersenne twister by Marsaglia's polar method: the
// sequence std::normal_distribution<double>(0, 1) gives on std::mt19937_64 in libstdc++, bit for
// bit, written so that the random bits steer no branch but the polar method's own.
#pragma once

#include <cstdint>
#include <cstring>

#include "pigeon/mersenne_twister_64.hpp"

namespace pigeon {

typedef double DoublePair __attribute__((vector_size(16)));

// Two uniform draws in [0, 1), one from each lane's 64-bit word, as std::generate_canonical<double,
// 53> makes them. The compiler converts an unsigned 64-bit word to double with a branch on its top
// bit, which a random word mispredicts half the time; the word's two 32-bit halves, each exact as
// the bits of 2^52 + half less 2^52, added once, round the same.
inline DoublePair canonical_from_words(WordPair words) noexcept {
  const std::uint64_t two_to_52_bits = 0x4330000000000000u;
  const WordPair high_bits = (words >> 32) | two_to_52_bits, low_bits = (words & 0xffffffffu) | two_to_52_bits;
  DoublePair high, low;
  std::memcpy(&high, &high_bits, sizeof high);
  std::memcpy(&low, &low_bits, sizeof low);
  const DoublePair value = ((high - 0x1p52) * 4294967296.0 + (low - 0x1p52)) * 0x1p-64;
  // A value is at most 1; one that rounded to 1 becomes the largest double below it, the integer
  // just below 1's bits (a lane's comparison is -1 where true).
  const std::uint64_t one_bits = 0x3ff0000000000000u;
  WordPair value_bits;
  std::memcpy(&value_bits, &value, sizeof value_bits);
  value_bits += (WordPair)(value_bits == one_bits);
  DoublePair clamped;
  std::memcpy(&clamped, &value_bits, sizeof clamped);
  return clamped;
}

class StandardNormalDraws {
 public:
  explicit StandardNormalDraws(std::uint64_t seed) : generator_(seed) {}
  // The next count draws, in order. No allocation.
  void fill(double* draws, int count) noexcept;
  double next() noexcept;

 private:
  MersenneTwister64 generator_;
  double saved_ = 0.0;
  bool saved_available_ = false;
};

}  // namespace pigeon
