// One law step's inputs with 10 neighbours and 10 obstacles in view, so that every term of (4)-(10)
// runs: the workload of benchmarks/law_step_benchmark.cpp and of the law's CPU-time budget test.
#pragma once

#include <vector>

#include "pigeon/formation_avoidance_law.hpp"

namespace pigeon_test {

struct LawStepWorkload {
  std::vector<pigeon::NeighbourInput> neighbours = std::vector<pigeon::NeighbourInput>(10);
  std::vector<pigeon::ObstacleInput> obstacles = std::vector<pigeon::ObstacleInput>(10);
  pigeon::LawInputs inputs;

  LawStepWorkload() {
    using pigeon::Vector3;
    for (int k = 0; k < 10; ++k) {
      neighbours[k].state.position = Vector3(0.4 * k - 2.0, 0.3 * (k % 3), 2.0);
      neighbours[k].state.velocity = Vector3(1.0, 0.1 * k, 0.0);
      neighbours[k].formation_reference.position = Vector3(0.5 * k - 2.0, 0.0, 2.0);
      neighbours[k].is_consensus_neighbour = (k % 2) == 0;
      obstacles[k].id = k;
      obstacles[k].centre = Vector3(1.0 + 0.3 * k, 0.8 * (k % 5) - 1.6, 0.0);
      obstacles[k].radius = 0.25;
    }
    inputs.own.position = Vector3(0.0, 0.0, 2.0);
    inputs.own.velocity = Vector3(1.2, 0.0, 0.0);
    inputs.own_reference.position = Vector3(0.1, 0.1, 2.0);
    inputs.own_reference.velocity = Vector3(1.0, 0.0, 0.0);
    inputs.neighbours = neighbours.data();
    inputs.neighbour_count = 10;
    inputs.obstacles = obstacles.data();
    inputs.obstacle_count = 10;
  }
  LawStepWorkload(const LawStepWorkload&) = delete;  // inputs points into this object's vectors
  LawStepWorkload& operator=(const LawStepWorkload&) = delete;
};

}  // namespace pigeon_test
