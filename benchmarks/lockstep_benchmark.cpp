// Real-time factor of the lockstep simulator on one core: N vehicles in a grid formation flying
// through 10 cylinders, full cascade (law 20 Hz, attitude 50 Hz, rate 250 Hz), 1 kHz RK4 physics,
// sensor noise on, ring topology for the consensus term, every vehicle hearing every other (so the
// network and the collision term grow as N^2); 10 vehicles also with the safety filter on. Prints
// one JSON line per run.
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "benchmark_timing.hpp"
#include "pigeon/lockstep_simulator.hpp"

using namespace pigeon;

static SimulationConfig grid_config(int vehicle_count, double duration) {
  SimulationConfig config;
  config.vehicle_count = vehicle_count;
  config.duration = duration;
  const int columns = static_cast<int>(std::ceil(std::sqrt(vehicle_count)));
  for (int i = 0; i < vehicle_count; ++i) {
    const Vector3 offset(2.5 * (i % columns), -2.5 * (i / columns), 0.0);
    config.formation.offsets.push_back(offset);
    config.initial_positions.push_back(offset + Vector3(0.0, 0.0, 2.0));
    config.edges.emplace_back((i + 1) % vehicle_count, i);
  }
  config.formation.centre_start = Vector3(0.0, 0.0, 2.0);
  config.formation.centre_velocity = Vector3(0.0, -1.0, 0.0);
  for (int k = 0; k < 10; ++k) {
    ObstacleDescription cylinder;
    cylinder.centre = Vector3(2.5 * columns * (k % 5) / 5.0 + 1.2, -8.0 - 6.0 * (k / 5), 0.0);
    cylinder.radius = 0.3;
    config.obstacles.push_back(cylinder);
  }
  return config;
}

static void run_one(int vehicle_count, double duration, bool safety) {
  SimulationConfig config = grid_config(vehicle_count, duration);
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
