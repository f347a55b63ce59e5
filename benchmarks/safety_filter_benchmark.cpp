// One step of the safety filter with 10 neighbours and 10 obstacles in range, several binding
// (issue budget: at most 5 us). Per-call thread CPU time over many calls: p50, p99 and best.
// Prints one line of JSON for benchmarks/run_benchmarks.py.
#include <algorithm>
#include <cstdio>
#include <vector>

#include "benchmark_timing.hpp"
#include "pigeon/safety_filter.hpp"
#include "safety_filter_workload.hpp"

using namespace pigeon;

int main() {
  SafetyFilter filter;
  pigeon_test::SafetyFilterWorkload workload;
  double checksum = 0.0;
  int active = 0;
  // Batches of 100 calls (a single call is close to the clock's resolution); p99 over batches.
  const int batches = 4000;
  std::vector<double> per_call(batches);
  for (int batch = 0; batch < batches; ++batch) {
    const double start = pigeon_benchmark::thread_cpu_nanoseconds();
    for (int call = 0; call < 100; ++call) {
      workload.inputs.own.position.x() = 1e-4 * (call % 50);
      const SafetyOutput output = filter.filter(workload.inputs);
      checksum += output.acceleration.x();
      active = output.active_constraints;
    }
    per_call[batch] = (pigeon_benchmark::thread_cpu_nanoseconds() - start) / 100.0;
  }
  std::sort(per_call.begin(), per_call.end());
  std::printf(
      "{\"benchmark\": \"safety_filter_step\", \"neighbours\": 10, \"obstacles\": 10, \"active_constraints\": %d, "
      "\"median_ns\": %.1f, \"p99_ns\": %.1f, \"best_ns\": %.1f, \"checksum\": %.3g}\n",
      active, per_call[batches / 2], per_call[batches * 99 / 100], per_call.front(), checksum);
  return 0;
}
