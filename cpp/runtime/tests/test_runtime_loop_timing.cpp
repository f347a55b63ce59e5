// Loop timing: histogram percentiles against the exact order statistics, overflow and rebinning;
// PeriodicLoop's deadlines, overruns and skipped periods driven by given times; and a short real
// run of run_periodic_loops on CLOCK_MONOTONIC (generous bounds: this is a shared 2-core VM).
#include <algorithm>
#include <atomic>
#include <cstdio>
#include <random>
#include <stdexcept>
#include <vector>

#include "pigeon/loop_timing_histogram.hpp"
#include "pigeon/periodic_loop.hpp"
#include "test_support.hpp"

using namespace pigeon;

namespace {

void percentiles_match_order_statistics() {
  LatencyHistogram histogram(1000, 10000);  // 1 us bins to 10 ms
  CHECK(histogram.percentile_ns(0.5) == 0);
  std::mt19937_64 generator(7);
  std::lognormal_distribution<double> distribution(std::log(80e3), 0.6);  // ~80 us, a long tail
  std::vector<std::int64_t> values;
  for (int k = 0; k < 20000; ++k) {
    const std::int64_t value = static_cast<std::int64_t>(distribution(generator));
    values.push_back(value);
    histogram.record(value);
  }
  std::sort(values.begin(), values.end());
  for (double fraction : {0.5, 0.9, 0.99, 0.999}) {
    const std::size_t rank = static_cast<std::size_t>(std::ceil(fraction * values.size())) - 1;
    const std::int64_t exact = values[rank];
    const std::int64_t reported = histogram.percentile_ns(fraction);
    if (exact < 10000000) {
      CHECK(reported >= exact);         // the upper edge of the exact value's bin...
      CHECK(reported - exact <= 1000);  // ...within one bin width
    }
  }
  CHECK(histogram.count() == 20000);
  CHECK(histogram.max_ns() == values.back());
  CHECK(histogram.percentile_ns(1.0) <= values.back());
}

void overflow_negative_and_rebin() {
  LatencyHistogram histogram(1000, 100);  // to 100 us
  histogram.record(-5);                   // bin 0
  histogram.record(1500);                 // bin 1
  histogram.record(99999);                // bin 99
  histogram.record(250000);               // overflow
  histogram.record(400000);               // overflow
  CHECK(histogram.bin(0) == 1 && histogram.bin(1) == 1 && histogram.bin(99) == 1);
  CHECK(histogram.overflow_count() == 2);
  CHECK(histogram.max_ns() == 400000);
  CHECK(histogram.percentile_ns(0.6) == 100000);  // the third of five, in bin 99
  CHECK(histogram.percentile_ns(0.8) == 400000);  // in the overflow bin: the largest recording
  std::int32_t coarse[6];
  histogram.rebin(20000, coarse, 6);  // 20 us bins: [0,20) [20,40) ... [80,100) and >= 100 us
  CHECK(coarse[0] == 2 && coarse[4] == 1 && coarse[5] == 2);
  CHECK(coarse[1] == 0 && coarse[2] == 0 && coarse[3] == 0);
  std::int32_t narrow[3];
  histogram.rebin(20000, narrow, 3);  // everything from 40 us up lands in the last bin
  CHECK(narrow[0] == 2 && narrow[1] == 0 && narrow[2] == 3);
  histogram.clear();
  CHECK(histogram.count() == 0 && histogram.max_ns() == 0 && histogram.overflow_count() == 0);
  bool threw = false;
  try {
    const LatencyHistogram zero_width(0, 10);
  } catch (const std::invalid_argument&) {
    threw = true;
  }
  CHECK(threw);
}

void deadlines_overruns_and_skips() {
  const std::int64_t ms = 1000000;
  PeriodicLoop loop("rate", 250.0);  // 4 ms
  CHECK(loop.period_ns() == 4 * ms);
  loop.start(100 * ms);
  CHECK(!loop.is_due(100 * ms - 1) && loop.is_due(100 * ms));
  loop.complete(100 * ms + 50000, 20000, 100 * ms + 80000);  // woke 50 us late, 20 us of work
  CHECK(loop.deadline_ns() == 104 * ms);
  CHECK(loop.timing().periods == 1 && loop.timing().overruns == 0);
  CHECK(loop.timing().wake_latency.max_ns() == 50000);
  CHECK(loop.timing().compute.max_ns() == 20000);
  loop.complete(104 * ms, 5 * ms, 109 * ms);  // ended after the next deadline (108): an overrun, not a skip
  CHECK(loop.deadline_ns() == 108 * ms);
  CHECK(loop.timing().overruns == 1 && loop.timing().skipped == 0);
  loop.complete(108 * ms + 9 * ms, 10000, 117 * ms + 10000);  // woke 9 ms late: 112 and 116 passed
  CHECK(loop.deadline_ns() == 116 * ms);                      // runs once, late, for the latest passed deadline
  CHECK(loop.timing().skipped == 1);
  CHECK(loop.timing().overruns == 3);
  CHECK(loop.timing().periods == 4);

  PeriodicLoop physics("physics", 1000.0, MissedDeadlinePolicy::CatchUp, 5);
  physics.start(0);
  physics.complete(3 * ms, 1000, 3 * ms + 1000);  // 3 ms late: every deadline is served
  CHECK(physics.deadline_ns() == 1 * ms);
  CHECK(physics.timing().skipped == 0 && physics.timing().overruns == 1);
  physics.complete(3 * ms, 1000, 20 * ms);  // far behind: only 5 periods of backlog are kept
  CHECK(physics.deadline_ns() == 15 * ms);
  CHECK(physics.timing().skipped == 13);
}

void runs_three_rates_on_the_clock() {
  PeriodicLoop loops[] = {PeriodicLoop("law", 20.0), PeriodicLoop("attitude", 50.0), PeriodicLoop("rate", 250.0)};
  std::atomic<bool> stop{false};
  int calls[3] = {0, 0, 0};
  int publishes = 0;
  const std::int64_t start = monotonic_now_ns() + 2000000;
  run_periodic_loops(
      loops, 3, start, stop,
      [&](int loop, std::int64_t wake) {
        ++calls[loop];
        return wake < start + 400000000;  // 0.4 s
      },
      [&](int) { ++publishes; });
  std::printf("0.4 s on the clock: law %d, attitude %d, rate %d calls; rate wake-up p50 %.0f us p99 %.0f us\n",
              calls[0], calls[1], calls[2], loops[2].timing().wake_latency.percentile_ns(0.5) / 1e3,
              loops[2].timing().wake_latency.percentile_ns(0.99) / 1e3);
  // Deadlines at 0, 50, ... ms: 9 law calls in [0, 400] ms, 21 attitude, 101 rate (the last may stop
  // early). Never more; fewer only when a stall of the shared machine made a loop skip deadlines,
  // and then every deadline is still counted as a period.
  CHECK(calls[0] >= 7 && calls[0] <= 9);
  CHECK(calls[1] >= 16 && calls[1] <= 21);
  CHECK(calls[2] >= 80 && calls[2] <= 101);
  CHECK(publishes == calls[0] + calls[1] + calls[2]);
  CHECK(loops[2].timing().periods == static_cast<std::uint64_t>(calls[2]) + loops[2].timing().skipped);
  CHECK(loops[2].timing().periods >= 99);
  CHECK(loops[2].timing().wake_latency.percentile_ns(0.5) < 4000000);  // well under a period
}

}  // namespace

int main() {
  percentiles_match_order_statistics();
  overflow_negative_and_rebin();
  deadlines_overruns_and_skips();
  runs_three_rates_on_the_clock();
  return pigeon_test::test_exit_code();
}
