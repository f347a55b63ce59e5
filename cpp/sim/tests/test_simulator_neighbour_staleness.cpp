// The lockstep simulator's staleness and extrapolation of neighbour state, flown: two vehicles
// swap places head-on over a network whose latency makes every neighbour message stale on arrival.
// Extrapolated by its age, a neighbour's state is where the neighbour is now, so the pass is the
// one flown without latency; taken as it was sent, the neighbour is seen where it was and the two
// come closer.
#include <cmath>
#include <cstdio>

#include "pigeon/lockstep_simulator.hpp"
#include "test_support.hpp"

using namespace pigeon;

namespace {

// Vehicle 0 starts at vehicle 1's slot and the other way round, a little off the common line so
// that they pass rather than stall. No consensus edges: only the collision term couples them.
SimulationConfig swap_places(double latency, double neighbour_timeout) {
  SimulationConfig config;
  config.vehicle_count = 2;
  config.initial_positions = {Vector3(3.0, 0.15, 2.0), Vector3(-3.0, -0.15, 2.0)};
  config.formation.offsets = {Vector3(-3.0, 0.0, 0.0), Vector3(3.0, 0.0, 0.0)};
  config.formation.centre_start = Vector3(0.0, 0.0, 2.0);
  config.duration = 8.0;
  config.neighbour_timeout = neighbour_timeout;
  config.network.latency = latency;
  // On the raw samples, as the figures below were measured (and their counterpart without
  // extrapolation): the estimator smooths the pass and moves all of them by ~0.05 m.
  config.cascade.estimator.kind = StateEstimatorKind::None;
  return config;
}

double smallest_separation(const SimulationConfig& config) {
  LockstepSimulator simulator(config);
  double smallest = 1e9;
  while (simulator.time() < config.duration - 1e-9) {
    simulator.step();
    smallest = std::fmin(smallest, (simulator.vehicle_state(0).position - simulator.vehicle_state(1).position).norm());
  }
  return smallest;
}

void a_stale_neighbour_is_avoided_where_it_is_now() {
  const double without_latency = smallest_separation(swap_places(0.0, 0.5));
  // 0.3 s late, stale after 0.1 s: every message the law uses is 0.3-0.35 s old and extrapolated.
  const double with_latency = smallest_separation(swap_places(0.3, 0.1));
  std::printf("swap places: smallest separation %.3f m without latency, %.3f m with 0.3 s of it\n", without_latency,
              with_latency);
  // Deterministic (seeded) runs. Measured: 0.342 m without latency, 0.343 m with it. With the
  // neighbour taken as it was sent (no extrapolation), 0.206 m: 0.136 m closer.
  CHECK(std::fabs(with_latency - without_latency) < 0.03);
  CHECK(with_latency > 0.3);
}

}  // namespace

int main() {
  a_stale_neighbour_is_avoided_where_it_is_now();
  return pigeon_test::test_exit_code();
}
