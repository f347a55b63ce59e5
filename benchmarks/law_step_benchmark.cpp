// One update() of the distributed law with 10 neighbours and 10 obstacles in view (DESIGN budget:
// at most 5 us). Prints one line of JSON for benchmarks/run_benchmarks.py.
#include <cstdio>
#include <vector>

#include "benchmark_timing.hpp"
#include "pigeon/formation_avoidance_law.hpp"

using namespace pigeon;

int main() {
  FormationAvoidanceLaw law;
  std::vector<NeighbourInput> neighbours(10);
  std::vector<ObstacleInput> obstacles(10);
  for (int k = 0; k < 10; ++k) {
    neighbours[k].state.position = Vector3(0.4 * k - 2.0, 0.3 * (k % 3), 2.0);
    neighbours[k].state.velocity = Vector3(1.0, 0.1 * k, 0.0);
    neighbours[k].formation_reference.position = Vector3(0.5 * k - 2.0, 0.0, 2.0);
    neighbours[k].is_consensus_neighbour = (k % 2) == 0;
    obstacles[k].id = k;
    obstacles[k].centre = Vector3(1.0 + 0.3 * k, 0.8 * (k % 5) - 1.6, 0.0);
    obstacles[k].radius = 0.25;
  }
  LawInputs inputs;
  inputs.own.position = Vector3(0.0, 0.0, 2.0);
  inputs.own.velocity = Vector3(1.2, 0.0, 0.0);
  inputs.own_reference.position = Vector3(0.1, 0.1, 2.0);
  inputs.own_reference.velocity = Vector3(1.0, 0.0, 0.0);
  inputs.neighbours = neighbours.data();
  inputs.neighbour_count = 10;
  inputs.obstacles = obstacles.data();
  inputs.obstacle_count = 10;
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
