// Tests of MersenneTwister64: the same words as std::mt19937_64 for several seeds, across many
// regenerations of the state, two at a time, and the standard's check value (the 10 000th word for the default seed).
#include <cstdint>
#include <random>

#include "pigeon/mersenne_twister_64.hpp"
#include "test_support.hpp"

using namespace pigeon;

namespace {

void test_same_words_as_the_standard_engine() {
  for (const std::uint64_t seed :
       {std::uint64_t{0}, std::uint64_t{5489}, std::uint64_t{12345678901234567ull}, ~std::uint64_t{0}}) {
    std::mt19937_64 expected(seed);
    MersenneTwister64 actual(seed);
    int differing = 0;
    for (int word = 0; word < 1000000; ++word) differing += actual() != expected();
    CHECK(differing == 0);
  }
}

// next_two gives what two calls give, also across a regeneration (one word taken alone first puts
// the pairs astride the end of the state).
void test_two_words_at_a_time() {
  for (const int alone_first : {0, 1}) {
    std::mt19937_64 expected(77);
    MersenneTwister64 actual(77);
    int differing = 0;
    for (int k = 0; k < alone_first; ++k) differing += actual() != expected();
    for (int pair = 0; pair < 100000; ++pair) {
      const WordPair words = actual.next_two();
      differing += words[0] != expected();
      differing += words[1] != expected();
      if (pair % 5 == 4) differing += actual() != expected();
    }
    CHECK(differing == 0);
  }
}

void test_the_check_value() {
  MersenneTwister64 engine(5489);
  std::uint64_t word = 0;
  for (int k = 0; k < 10000; ++k) word = engine();
  CHECK(word == 9981545732273789042ull);
}

}  // namespace

int main() {
  test_same_words_as_the_standard_engine();
  test_two_words_at_a_time();
  test_the_check_value();
  return pigeon_test::test_exit_code();
}
