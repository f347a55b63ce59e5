// Cost of the lockstep simulator per vehicle-second as the swarm grows: N vehicles in a square grid
// at 3 m spacing flying through ten poles, ring topology, full cascade, 1 kHz physics, sensor noise
// on; the network either range-limited (every vehicle hears the few within range) or complete.
// advance() only (nothing recorded). Prints one JSON line:
//
//   lockstep_scaling_benchmark VEHICLES RANGE_M|inf SIMULATED_SECONDS [THREADS]
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>

#include "benchmark_timing.hpp"
#include "grid_through_poles.hpp"
#include "pigeon/lockstep_simulator.hpp"

using namespace pigeon;

namespace {

SimulationConfig grid_through_poles(int vehicle_count, double range, double duration) {
  SimulationConfig config = pigeon_test::grid_through_poles(vehicle_count, 3.0, duration);
  config.network.range = range;
  return config;
}

double process_cpu_seconds() {
  rusage usage;
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4 && argc != 5) {
    std::fprintf(stderr, "usage: %s VEHICLES RANGE_M|inf SIMULATED_SECONDS [THREADS]\n", argv[0]);
    return 2;
  }
  const int vehicle_count = std::atoi(argv[1]);
  const double range = std::strcmp(argv[2], "inf") == 0 ? std::numeric_limits<double>::infinity() : std::atof(argv[2]);
  const double duration = std::atof(argv[3]);
  SimulationConfig config = grid_through_poles(vehicle_count, range, duration);
  config.threads = argc == 5 ? std::atoi(argv[4]) : 1;
  const auto construction_start = std::chrono::steady_clock::now();
  LockstepSimulator simulator(config);
  const double construction_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - construction_start).count();
  const auto steps = static_cast<std::uint64_t>(std::llround(duration * config.physics_rate_hz));
  const double cpu_start = process_cpu_seconds();
  const auto wall_start = std::chrono::steady_clock::now();
  simulator.advance(steps);
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  const double cpu_s = process_cpu_seconds() - cpu_start;
  rusage usage;
  getrusage(RUSAGE_SELF, &usage);
  double smallest_height = std::numeric_limits<double>::infinity();
  for (int i = 0; i < vehicle_count; ++i)
    smallest_height = std::fmin(smallest_height, simulator.vehicle_state(i).position.z());
  std::printf(
      "{\"benchmark\": \"lockstep_scaling\", \"vehicles\": %d, \"threads\": %d, \"range_m\": %s, \"simulated_s\": "
      "%.3f, "
      "\"wall_s\": %.3f, \"cpu_s\": %.3f, \"real_time_factor\": %.3f, \"ms_per_vehicle_second\": %.4f, "
      "\"construction_s\": %.3f, \"peak_rss_mb\": %.1f, \"lowest_vehicle_m\": %.3f}\n",
      vehicle_count, config.threads, std::isfinite(range) ? argv[2] : "null", duration, wall_s, cpu_s,
      duration / wall_s, 1e3 * wall_s / (duration * vehicle_count), construction_s,
      static_cast<double>(usage.ru_maxrss) / 1024.0, smallest_height);
  return 0;
}
