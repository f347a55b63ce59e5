// wrapped_angle is std::remainder(angle, 2 pi) bit for bit: at and next to +-pi, zeros of either
// sign, infinities and NaN, multiples of pi, and a million angles over +-100 rad.
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "pigeon/math_types.hpp"
#include "test_support.hpp"

using namespace pigeon;

namespace {

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void test_same_bits_as_the_remainder() {
  const double infinity = std::numeric_limits<double>::infinity();
  std::vector<double> angles = {0.0,
                                -0.0,
                                kPi,
                                -kPi,
                                std::nextafter(kPi, infinity),
                                std::nextafter(-kPi, -infinity),
                                std::nextafter(kPi, 0.0),
                                3.0 * kPi,
                                -3.0 * kPi,
                                2.0 * kPi,
                                1e300,
                                std::numeric_limits<double>::denorm_min(),
                                infinity,
                                -infinity,
                                std::numeric_limits<double>::quiet_NaN()};
  std::mt19937_64 random(3);
  std::uniform_real_distribution<double> spread(-100.0, 100.0);
  for (int k = 0; k < 1000000; ++k) angles.push_back(spread(random));
  int differing = 0;
  for (const double angle : angles) differing += !same_bits(wrapped_angle(angle), std::remainder(angle, 2.0 * kPi));
  CHECK(differing == 0);
  CHECK(wrapped_angle(3.5) < 0.0 && std::fabs(wrapped_angle(3.5) - (3.5 - 2.0 * kPi)) < 1e-15);
}

}  // namespace

int main() {
  test_same_bits_as_the_remainder();
  return pigeon_test::test_exit_code();
}
