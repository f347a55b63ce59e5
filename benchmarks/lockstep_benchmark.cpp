// Real-time factor of the lockstep simulator on one core: N vehicles in a grid formation flying
// through 10 cylinders, full cascade (law 20 Hz, attitude 50 Hz, rate 250 Hz), 1 kHz RK4 physics,
// sensor noise on, ring topology for the consensus term, every vehicle hearing every other (so the
// network and the collision term grow as N^2); 10 vehicles also with the safety filter on. Prints
// one JSON line per run.
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "benchmark_timing.hpp"
#include "grid_through_poles.hpp"
#include "pigeon/lockstep_simulator.hpp"

using namespace pigeon;

static void run_one(int vehicle_count, double duration, bool safety) {
  SimulationConfig config = pigeon_test::grid_through_poles(vehicle_count, 2.5, duration);
  if (safety) config.safety_filter = SafetyFilterKind::Barrier;
  LockstepSimulator simulator(config);
  const double start = pigeon_benchmark::thread_cpu_nanoseconds();
  const SimulationRecord record = simulator.run();
  const double cpu_seconds = (pigeon_benchmark::thread_cpu_nanoseconds() - start) * 1e-9;
  std::printf(
      "{\"benchmark\": \"lockstep\", \"vehicles\": %d, \"obstacles\": 10, \"safety_filter\": %s, "
      "\"simulated_s\": %.2f, \"cpu_s\": %.4f, \"real_time_factor\": %.1f, \"vehicle_steps_per_s\": %.3g, "
      "\"samples\": %zu, \"safety_acted_share\": %.3f}\n",
      vehicle_count, safety ? "true" : "false", duration, cpu_seconds, duration / cpu_seconds,
      vehicle_count * duration * 1000.0 / cpu_seconds, record.times.size(),
      record.safety_totals.steps > 0
          ? static_cast<double>(record.safety_totals.acted_steps) / static_cast<double>(record.safety_totals.steps)
          : 0.0);
  std::fflush(stdout);
}

int main(int argc, char** argv) {
  const int largest = argc > 1 ? std::atoi(argv[1]) : 1000;
  for (int vehicle_count : {10, 100, 1000}) {
    if (vehicle_count > largest) break;
    // About the same work per size: fewer simulated seconds for bigger swarms.
    const double duration = vehicle_count <= 10 ? 20.0 : (vehicle_count <= 100 ? 1.0 : 0.1);
    run_one(vehicle_count, duration, false);
    if (vehicle_count == 10) run_one(vehicle_count, duration, true);
  }
  return 0;
}
