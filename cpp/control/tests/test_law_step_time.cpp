// The README's "budget 5 us" for one law step with 10 neighbours and 10 obstacles in view: the median
// thread CPU time per update() over 21 rounds of 20 000 steps must stay under 5 us. About ten times
// what `make bench` measures (0.44-0.63 us), so load on a shared machine does not fail it, a step
// that became an order of magnitude slower does. Thread CPU time: time spent off the CPU does not count.
#include <time.h>

#include <algorithm>
#include <cstdio>
#include <vector>

#include "law_step_workload.hpp"
#include "pigeon/formation_avoidance_law.hpp"
#include "test_support.hpp"

using namespace pigeon;

namespace {

constexpr double kBudgetNanoseconds = 5000.0;

double thread_cpu_nanoseconds() {
  timespec now;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
  return 1e9 * static_cast<double>(now.tv_sec) + static_cast<double>(now.tv_nsec);
}

void test_median_law_step_is_within_the_budget() {
  FormationAvoidanceLaw law;
  pigeon_test::LawStepWorkload workload;
  LawInputs& inputs = workload.inputs;

  const int rounds = 21;
  const int steps_per_round = 20000;
  std::vector<double> per_step(rounds);
  double checksum = 0.0;
  int detected = 0;
  for (int round = 0; round < rounds; ++round) {
    const double start = thread_cpu_nanoseconds();
    for (int step = 0; step < steps_per_round; ++step) {
      inputs.own.position.x() = 1e-6 * (step % 7);
      const LawOutput output = law.update(inputs, 0.05);
      checksum += output.acceleration.x();
      detected = output.detected_obstacle_count;
    }
    per_step[round] = (thread_cpu_nanoseconds() - start) / steps_per_round;
  }
  std::sort(per_step.begin(), per_step.end());
  const double median = per_step[rounds / 2];
  std::printf("law step, 10 neighbours + 10 obstacles: median %.1f ns, best %.1f ns (budget %.0f ns), checksum %.3g\n",
              median, per_step.front(), kBudgetNanoseconds, checksum);
  CHECK(detected > 0);  // the obstacle terms ran, so the time is that of a full step
  CHECK(median < kBudgetNanoseconds);
}

}  // namespace

int main() {
  test_median_law_step_is_within_the_budget();
  return pigeon_test::test_exit_code();
}
