// A filter step with 10 neighbours and 10 obstacles in range, several of them binding, shared by
// the filter's time test and its benchmark.
#pragma once

#include <cmath>

#include "pigeon/safety_filter.hpp"

namespace pigeon_test {

struct SafetyFilterWorkload {
  pigeon::SafetyNeighbour neighbours[10];
  pigeon::SafetyObstacle obstacles[10];
  pigeon::SafetyInputs inputs;

  SafetyFilterWorkload() {
    using pigeon::Vector3;
    inputs.own.velocity = Vector3(1.5, 0.5, 0.0);
    inputs.desired_acceleration = Vector3(3.0, 1.0, 0.0);
    for (int k = 0; k < 10; ++k) {
      const double angle = 0.6 * k;
      const double distance = 1.2 + 0.25 * k;
      neighbours[k].position = Vector3(distance * std::cos(angle), distance * std::sin(angle), 0.05 * k);
      neighbours[k].velocity = Vector3(-std::cos(angle), -0.5 * std::sin(angle), 0.0);
      neighbours[k].age = 0.05;
      const Vector3 normal(-std::cos(angle + 0.3), -std::sin(angle + 0.3), 0.0);
      obstacles[k].nearest_point = -normal * (0.9 + 0.3 * k);
      obstacles[k].normal = normal;
      obstacles[k].velocity = k % 3 == 0 ? Vector3(0.5, 0.0, 0.0) : Vector3::Zero();
    }
    inputs.neighbours = neighbours;
    inputs.neighbour_count = 10;
    inputs.obstacles = obstacles;
    inputs.obstacle_count = 10;
  }
};

}  // namespace pigeon_test
