// The scaling workload of the lockstep benchmarks and tests: N vehicles in a square grid formation
// flying along -y through ten poles of radius 0.3 m, a ring topology for the consensus term.
#pragma once

#include <cmath>

#include "pigeon/simulation_config.hpp"

namespace pigeon_test {

inline pigeon::SimulationConfig grid_through_poles(int vehicle_count, double spacing, double duration) {
  using pigeon::Vector3;
  pigeon::SimulationConfig config;
  config.vehicle_count = vehicle_count;
  config.duration = duration;
  const int columns = static_cast<int>(std::ceil(std::sqrt(vehicle_count)));
  for (int i = 0; i < vehicle_count; ++i) {
    const Vector3 offset(spacing * (i % columns), -spacing * (i / columns), 0.0);
    config.formation.offsets.push_back(offset);
    config.initial_positions.push_back(offset + Vector3(0.0, 0.0, 2.0));
    config.edges.emplace_back((i + 1) % vehicle_count, i);
  }
  config.formation.centre_start = Vector3(0.0, 0.0, 2.0);
  config.formation.centre_velocity = Vector3(0.0, -1.0, 0.0);
  for (int k = 0; k < 10; ++k) {
    pigeon::ObstacleDescription pole;
    pole.centre = Vector3(spacing * columns * (k % 5) / 5.0 + 1.2, -8.0 - 6.0 * (k / 5), 0.0);
    pole.radius = 0.3;
    config.obstacles.push_back(pole);
  }
  return config;
}

}  // namespace pigeon_test
