// Tests of StandardNormalDraws: with libstdc++, the same bits as std::normal_distribution on
// std::mt19937_64 for any way of splitting the draws into calls; the uniform conversion (two words
// at a time, each in either lane) against std::generate_canonical on the words where rounding
// matters; the moments of the draws.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "pigeon/standard_normal_draws.hpp"
#include "test_support.hpp"

using namespace pigeon;

namespace {

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// An engine that returns one fixed word, to feed std::generate_canonical a chosen word.
struct FixedWord {
  using result_type = std::uint64_t;
  std::uint64_t word;
  static constexpr result_type min() { return 0; }
  static constexpr result_type max() { return std::numeric_limits<result_type>::max(); }
  result_type operator()() const { return word; }
};

void test_uniform_conversion_rounds_as_the_standard_library() {
  std::vector<std::uint64_t> words = {0,
                                      1,
                                      (std::uint64_t{1} << 53) - 1,
                                      (std::uint64_t{1} << 53) + 1,
                                      (std::uint64_t{1} << 63) - 1,
                                      std::uint64_t{1} << 63,
                                      (std::uint64_t{1} << 63) + 1,
                                      (std::uint64_t{1} << 63) + 0x400,  // a tie, rounds to even
                                      (std::uint64_t{1} << 63) + 0xc00,  // a tie, rounds up
                                      ~std::uint64_t{0},                 // rounds to 2^64: clamped below 1
                                      ~std::uint64_t{0} - 0x3ff,
                                      ~std::uint64_t{0} - 0x400};
  std::mt19937_64 random_words(99);
  for (int index = 0; index < 100000; ++index) {
    const std::uint64_t word = random_words();
    words.push_back(word);
    words.push_back((word & ~std::uint64_t{0x7ff}) | 0x400);  // ties at every exponent
  }
  // Each word in either lane (beside the next word, and beside the previous one).
  int differing = 0;
  for (std::size_t index = 0; index + 1 < words.size(); ++index) {
    const DoublePair pair = canonical_from_words(WordPair{words[index], words[index + 1]});
    for (int lane = 0; lane < 2; ++lane) {
      FixedWord engine{words[index + static_cast<std::size_t>(lane)]};
      const double expected = std::generate_canonical<double, std::numeric_limits<double>::digits>(engine);
      differing += !same_bits(pair[lane], expected);
      CHECK(pair[lane] >= 0.0 && pair[lane] < 1.0);
    }
  }
  CHECK(differing == 0);
}

#ifdef __GLIBCXX__
void test_same_bits_as_libstdcxx_in_any_split() {
  const int splits[] = {15, 1, 3, 8, 17, 2, 0, 16, 31};
  for (const std::uint64_t seed : {std::uint64_t{1}, std::uint64_t{42}, (std::uint64_t{1} << 63) + 5}) {
    std::mt19937_64 generator(seed);
    std::normal_distribution<double> normal(0.0, 1.0);
    StandardNormalDraws draws(seed);
    std::vector<double> batch(64);
    int differing = 0, total = 0;
    for (int call = 0; total < 1000000; ++call) {
      const int count = splits[call % 9];
      if (call % 7 == 3) {
        differing += !same_bits(draws.next(), normal(generator));
        ++total;
        continue;
      }
      draws.fill(batch.data(), count);
      for (int index = 0; index < count; ++index) differing += !same_bits(batch[index], normal(generator));
      total += count;
    }
    CHECK(differing == 0);
  }
}
#endif

void test_moments() {
  StandardNormalDraws draws(7);
  const int count = 400000;
  std::vector<double> values(count);
  draws.fill(values.data(), count);
  double sum = 0.0, squares = 0.0, fourth = 0.0;
  for (const double value : values) {
    sum += value;
    squares += value * value;
    fourth += value * value * value * value;
  }
  CHECK(std::fabs(sum / count) < 4.0 / std::sqrt(count));
  CHECK_NEAR(squares / count, 1.0, 0.01);
  CHECK_NEAR(fourth / count, 3.0, 0.05);
}

}  // namespace

int main() {
  test_uniform_conversion_rounds_as_the_standard_library();
#ifdef __GLIBCXX__
  test_same_bits_as_libstdcxx_in_any_split();
#endif
  test_moments();
  return pigeon_test::test_exit_code();
}
