// A range-limited swarm of 400 vehicles (a grid at 3 m, 10 m range, ring topology, ten poles, a
// lossy jittery network): once the first neighbours are heard, step() allocates nothing, though
// neither the network's queues nor the vehicles' neighbour lists were sized for every pair.
#include <cmath>
#include <cstdio>

#include "allocation_counter.hpp"
#include "grid_through_poles.hpp"
#include "pigeon/lockstep_simulator.hpp"
#include "test_support.hpp"

using namespace pigeon;

int main() {
  const int count = 400;
  SimulationConfig config = pigeon_test::grid_through_poles(count, 3.0, 10.0);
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
