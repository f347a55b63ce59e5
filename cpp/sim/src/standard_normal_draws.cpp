#include "pigeon/standard_normal_draws.hpp"

#include <cmath>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace pigeon {
namespace {

constexpr int kPairsPerBatch = 8;

// values[k] = sqrt(values[k] / divisors[k]), two at a time where the processor can: division and
// square root are correctly rounded either way.
void square_roots_of_quotients(double* values, const double* divisors, int count) noexcept {
  int k = 0;
#if defined(__SSE2__)
  for (; k + 1 < count; k += 2) {
    _mm_storeu_pd(values + k, _mm_sqrt_pd(_mm_div_pd(_mm_loadu_pd(values + k), _mm_loadu_pd(divisors + k))));
  }
#endif
  for (; k < count; ++k) values[k] = std::sqrt(values[k] / divisors[k]);
}

}  // namespace

// `+ 0.0` is the library's `* stddev + mean` with stddev 1 and mean 0: it turns -0 into +0.
void StandardNormalDraws::fill(double* draws, int count) noexcept {
  int written = 0;
  if (count > 0 && saved_available_) {
    saved_available_ = false;
    draws[written++] = saved_ + 0.0;
  }
  while (written < count) {
    const int pairs_left = (count - written + 1) / 2;
    const int pairs = pairs_left < kPairsPerBatch ? pairs_left : kPairsPerBatch;
    double xs[kPairsPerBatch], ys[kPairsPerBatch], squares[kPairsPerBatch];
    // Every attempt is stored; only an accepted one moves the cursor, so only the loop's end
    // depends on a draw.
    int accepted = 0;
    while (accepted < pairs) {
      const DoublePair xy = 2.0 * canonical_from_words(generator_.next_two()) - 1.0;
      const DoublePair squares_of_xy = xy * xy;
      const double square = squares_of_xy[0] + squares_of_xy[1];
      xs[accepted] = xy[0];
      ys[accepted] = xy[1];
      squares[accepted] = square;
      accepted += static_cast<int>(!(square > 1.0) & (square != 0.0));
    }
    double multipliers[kPairsPerBatch];
    for (int pair = 0; pair < pairs; ++pair) multipliers[pair] = -2.0 * std::log(squares[pair]);
    square_roots_of_quotients(multipliers, squares, pairs);
    for (int pair = 0; pair < pairs; ++pair) {
      const double multiplier = multipliers[pair];
      draws[written++] = ys[pair] * multiplier + 0.0;
      const double other = xs[pair] * multiplier;
      if (written < count) {
        draws[written++] = other + 0.0;
      } else {
        saved_ = other;
        saved_available_ = true;
      }
    }
  }
}

double StandardNormalDraws::next() noexcept {
  double draw;
  fill(&draw, 1);
  return draw;
}

}  // namespace pigeon
