// A range-limited swarm of 400 vehicles (a grid at 3 m, 10 m range, ring topology, ten poles, a
// lossy jittery network): once the first neighbours are heard, step() allocates nothing, though
// neither the network's queues nor the vehicles' neighbour lists were sized for every pair.
#include <cmath>
#include <cstdio>

#include "allocation_counter.hpp"
#include "pigeon/lockstep_simulator.hpp"
#include "test_support.hpp"

using namespace pigeon;

int main() {
  SimulationConfig config;
  const int count = 400, columns = 20;
  config.vehicle_count = count;
  for (int i = 0; i < count; ++i) {
    const Vector3 offset(3.0 * (i % columns), -3.0 * (i / columns), 0.0);
    config.formation.offsets.push_back(offset);
    config.initial_positions.push_back(offset + Vector3(0.0, 0.0, 2.0));
    config.edges.emplace_back((i + 1) % count, i);
  }
  config.formation.centre_start = Vector3(0.0, 0.0, 2.0);
  config.formation.centre_velocity = Vector3(0.0, -1.0, 0.0);
  for (int k = 0; k < 10; ++k) {
    ObstacleDescription pole;
    pole.centre = Vector3(3.0 * columns * (k % 5) / 5.0 + 1.2, -8.0 - 6.0 * (k / 5), 0.0);
    pole.radius = 0.3;
    config.obstacles.push_back(pole);
  }
  config.duration = 10.0;
  config.network.range = 10.0;
  config.network.latency = 0.01;
  config.network.jitter = 0.005;
  config.network.loss_probability = 0.1;

  LockstepSimulator simulator(config);
  for (int step = 0; step < 500; ++step) simulator.step();  // warm-up: first messages heard
  long long allocations = 0;
  {
    pigeon_test::AllocationCountingScope scope;
    for (int step = 0; step < 1500; ++step) simulator.step();
    allocations = scope.allocations();
  }
  std::printf("400 vehicles, range 10 m: %lld allocations over 1500 steps\n", allocations);
  CHECK(allocations == 0);
  CHECK(simulator.time() > 1.99);
  int near_neighbours = 0;
  for (int i = 0; i < count; ++i) near_neighbours += simulator.last_law_output(i).collision_active_count;
  CHECK(std::isfinite(simulator.vehicle_state(count / 2).position.norm()));
  std::printf("collision-active neighbour count summed over the swarm: %d\n", near_neighbours);
  return pigeon_test::test_exit_code();
}
