#include "pigeon/mersenne_twister_64.hpp"

#include <cstring>

namespace pigeon {
namespace {

constexpr int kShift = 156;  // m: the word each new word is taken against
constexpr std::uint64_t kMatrix = 0xb5026f5aa96619e9u;
constexpr std::uint64_t kUpperMask = ~std::uint64_t{0} << 31;
constexpr std::uint64_t kLowerMask = ~kUpperMask;

using Lanes = std::uint64_t __attribute__((vector_size(16)));

Lanes load(const std::uint64_t* words) {
  Lanes lanes;
  std::memcpy(&lanes, words, sizeof lanes);
  return lanes;
}

void store(std::uint64_t* words, Lanes lanes) { std::memcpy(words, &lanes, sizeof lanes); }

std::uint64_t twisted(std::uint64_t word, std::uint64_t next, std::uint64_t far) {
  const std::uint64_t joined = (word & kUpperMask) | (next & kLowerMask);
  return far ^ (joined >> 1) ^ ((joined & 1u) != 0 ? kMatrix : 0u);
}

// Words k and k + 1 of the new state; every word it reads from above k is still the old one.
void twist_two(std::uint64_t* state, int k, int far) {
  const Lanes joined = (load(state + k) & kUpperMask) | (load(state + k + 1) & kLowerMask);
  const Lanes odd = Lanes{0, 0} - (joined & 1u);
  store(state + k, load(state + far) ^ (joined >> 1) ^ (odd & kMatrix));
}

}  // namespace

MersenneTwister64::MersenneTwister64(std::uint64_t seed) noexcept {
  state_[0] = seed;
  for (int k = 1; k < kStateWords; ++k) {
    const std::uint64_t previous = state_[k - 1];
    state_[k] = 6364136223846793005u * (previous ^ (previous >> 62)) + static_cast<std::uint64_t>(k);
  }
}

void MersenneTwister64::regenerate() noexcept {
  int k = 0;
  for (; k < kStateWords - kShift; k += 2) twist_two(state_, k, k + kShift);
  for (; k + 2 < kStateWords; k += 2) twist_two(state_, k, k + kShift - kStateWords);
  for (; k < kStateWords - 1; ++k) state_[k] = twisted(state_[k], state_[k + 1], state_[k + kShift - kStateWords]);
  state_[kStateWords - 1] = twisted(state_[kStateWords - 1], state_[0], state_[kShift - 1]);
  next_ = 0;
}

}  // namespace pigeon
