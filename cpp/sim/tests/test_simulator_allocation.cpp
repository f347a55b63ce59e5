// The lockstep simulator's step() and the law's update() allocate nothing once constructed, with
// neighbours, obstacles (moving too), sensor noise, wind and a lossy, jittery network; and with the
// safety filter on, its FCL nearest points and its QP included (malloc family counted too).
#include <cstdio>
#include <vector>

#include "allocation_counter.hpp"
#include "pigeon/lockstep_simulator.hpp"
#include "test_support.hpp"

using namespace pigeon;

static SimulationConfig busy_config() {
  SimulationConfig config;
  config.vehicle_count = 4;
  for (int i = 0; i < 4; ++i) {
    config.initial_positions.emplace_back(2.0 * i, 0.0, 2.0);
    config.formation.offsets.emplace_back(2.0 * i - 3.0, 0.0, 0.0);
  }
  config.formation.centre_start = Vector3(3.0, 0.0, 2.0);
  config.formation.centre_velocity = Vector3(0.0, -0.8, 0.0);
  config.formation.centre_start_time = 0.5;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      if (i != j) config.edges.emplace_back(j, i);
    }
  }
  ObstacleDescription parked;
  parked.is_quadrotor = true;
  parked.shape = ObstacleShape::Sphere;
  parked.radius = 0.25;
  parked.centre = Vector3(1.0, -3.0, 2.0);
  config.obstacles.push_back(parked);
  ObstacleDescription moving;
  moving.centre = Vector3(-4.0, -4.0, 0.0);
  moving.motion = ObstacleMotionKind::ConstantVelocity;
  moving.velocity = Vector3(1.0, 0.0, 0.0);
  config.obstacles.push_back(moving);
  config.duration = 10.0;
  config.wind.steady = Vector3(0.5, 0.0, 0.0);
  config.wind.gust_stddev = 0.5;
  config.network.latency = 0.01;
  config.network.jitter = 0.005;
  config.network.loss_probability = 0.1;
  return config;
}

int main() {
  // The counter counts: an allocation made on purpose moves it.
  const long long before_probe = pigeon_test::allocation_count();
  std::vector<int>* probe = new std::vector<int>(16);
  CHECK(pigeon_test::allocation_count() >= before_probe + 2);
  delete probe;

  LockstepSimulator simulator(busy_config());
  for (int step = 0; step < 1000; ++step) simulator.step();  // warm-up: first messages heard
  const long long before = pigeon_test::allocation_count();
  for (int step = 0; step < 5000; ++step) simulator.step();
  CHECK(pigeon_test::allocation_count() == before);
  CHECK(simulator.time() > 5.9);

  SimulationConfig filtered_config = busy_config();
  filtered_config.safety_filter = SafetyFilterKind::Barrier;
  filtered_config.initial_positions[1].x() = 1.0;  // 1 m from its neighbour: the filter has work
  LockstepSimulator filtered(filtered_config);
  for (int step = 0; step < 1000; ++step) filtered.step();
  int acted = 0;
  long long filtered_allocations = 0;
  {
    pigeon_test::AllocationCountingScope scope;
    for (int step = 0; step < 5000; ++step) {
      filtered.step();
      for (int i = 0; i < 4; ++i) acted += filtered.last_safety_output(i).acted ? 1 : 0;
    }
    filtered_allocations = scope.allocations();
  }
  std::printf("lockstep with the safety filter: %lld allocations over 5000 steps; acted in %d vehicle-steps\n",
              filtered_allocations, acted);
  CHECK(filtered_allocations == 0);
  CHECK(acted > 0);

  FormationAvoidanceLaw law;
  std::vector<NeighbourInput> neighbours(8);
  std::vector<ObstacleInput> obstacles(8);
  for (int k = 0; k < 8; ++k) {
    neighbours[k].state.position = Vector3(0.3 * k, 0.5, 2.0);
    neighbours[k].is_consensus_neighbour = true;
    obstacles[k].id = k;
    obstacles[k].centre = Vector3(1.0 + k, 0.2 * k, 0.0);
    obstacles[k].radius = 0.3;
  }
  LawInputs inputs;
  inputs.own.velocity = Vector3(1.0, 0.0, 0.0);
  inputs.neighbours = neighbours.data();
  inputs.neighbour_count = 8;
  inputs.obstacles = obstacles.data();
  inputs.obstacle_count = 8;
  const long long before_law = pigeon_test::allocation_count();
  double sum = 0.0;
  for (int call = 0; call < 1000; ++call) sum += law.update(inputs, 0.05).acceleration.norm();
  CHECK(pigeon_test::allocation_count() == before_law);
  CHECK(sum > 0.0);
  return pigeon_test::test_exit_code();
}
