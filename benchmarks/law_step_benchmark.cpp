// One update() of the distributed law with 10 neighbours and 10 obstacles in view (DESIGN budget:
// at most 5 us). Prints one line of JSON for benchmarks/run_benchmarks.py.
#include <cstdio>

#include "benchmark_timing.hpp"
#include "law_step_workload.hpp"
#include "pigeon/formation_avoidance_law.hpp"

using namespace pigeon;

int main() {
  FormationAvoidanceLaw law;
  pigeon_test::LawStepWorkload workload;
  LawInputs& inputs = workload.inputs;
  double checksum = 0.0;
  const auto timing = pigeon_benchmark::nanoseconds_per_call(21, 20000, [&](int call) {
    inputs.own.position.x() = 1e-6 * (call % 7);
    checksum += law.update(inputs, 0.05).acceleration.x();
  });
  std::printf(
      "{\"benchmark\": \"law_step\", \"neighbours\": 10, \"obstacles\": 10, \"median_ns\": %.1f, "
      "\"best_ns\": %.1f, \"checksum\": %.3g}\n",
      timing.median_ns, timing.best_ns, checksum);
  return 0;
}
