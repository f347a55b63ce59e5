// The lockstep step on 1, 2 and 3 threads gives bit-identical records (a range-limited, lossy,
// jittery swarm with wind gusts and the safety filter on), and so does advance() in any chunks;
// the threaded step allocates nothing;
// StepThreadPool covers every index exactly once whatever the split.
#include <cstdio>
#include <cstring>
#include <vector>

#include "allocation_counter.hpp"
#include "pigeon/lockstep_simulator.hpp"
#include "pigeon/step_thread_pool.hpp"
#include "test_support.hpp"

using namespace pigeon;

namespace {

SimulationConfig swarm(int threads) {
  SimulationConfig config;
  const int count = 60, columns = 8;
  config.vehicle_count = count;
  for (int i = 0; i < count; ++i) {
    const Vector3 offset(2.0 * (i % columns), -2.0 * (i / columns), 0.0);
    config.formation.offsets.push_back(offset);
    config.initial_positions.push_back(offset + Vector3(0.3 * (i % 3), 0.0, 2.0));
    config.edges.emplace_back((i + 1) % count, i);
  }
  config.formation.centre_start = Vector3(0.0, 0.0, 2.0);
  config.formation.centre_velocity = Vector3(0.0, -1.0, 0.0);
  for (int k = 0; k < 6; ++k) {
    ObstacleDescription pole;
    pole.centre = Vector3(2.5 * k, -5.0 - 2.0 * (k % 2), 0.0);
    pole.radius = 0.3;
    config.obstacles.push_back(pole);
  }
  config.duration = 3.0;
  config.record_rate_hz = 100;
  config.wind.gust_stddev = 0.5;
  config.network.range = 6.0;
  config.network.latency = 0.01;
  config.network.jitter = 0.005;
  config.network.loss_probability = 0.1;
  config.network.burst_enter_probability = 0.05;
  config.network.burst_exit_probability = 0.3;
  config.safety_filter = SafetyFilterKind::Barrier;
  config.threads = threads;
  return config;
}

template <typename Value>
bool same_bits(const std::vector<Value>& a, const std::vector<Value>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(Value)) == 0);
}

bool same_record(const SimulationRecord& a, const SimulationRecord& b) {
  return same_bits(a.times, b.times) && same_bits(a.positions, b.positions) && same_bits(a.velocities, b.velocities) &&
         same_bits(a.roll_pitch_yaw, b.roll_pitch_yaw) && same_bits(a.reference_positions, b.reference_positions) &&
         same_bits(a.obstacle_clearances, b.obstacle_clearances) &&
         same_bits(a.detected_obstacles, b.detected_obstacles) && same_bits(a.collision_active, b.collision_active) &&
         same_bits(a.commanded_accelerations, b.commanded_accelerations) && same_bits(a.safety_acted, b.safety_acted) &&
         same_bits(a.safety_corrections, b.safety_corrections) && a.network.delivered == b.network.delivered &&
         a.network.lost == b.network.lost && a.network.out_of_range == b.network.out_of_range &&
         a.safety_totals.acted_steps == b.safety_totals.acted_steps;
}

bool same_state_bits(const QuadrotorState& a, const QuadrotorState& b) {
  const auto same = [](const double* x, const double* y, std::size_t count) {
    return std::memcmp(x, y, count * sizeof(double)) == 0;
  };
  return same(a.position.data(), b.position.data(), 3) && same(a.velocity.data(), b.velocity.data(), 3) &&
         same(a.attitude.coeffs().data(), b.attitude.coeffs().data(), 4) &&
         same(a.body_rates.data(), b.body_rates.data(), 3) && same(a.motor_speeds.data(), b.motor_speeds.data(), 4);
}

}  // namespace

int main() {
  LockstepSimulator one_thread(swarm(1));
  const SimulationRecord reference = one_thread.run();
  CHECK(reference.network.out_of_range > 0 && reference.network.lost > 0);
  CHECK(reference.safety_totals.acted_steps > 0);
  for (const int threads : {2, 3}) {
    LockstepSimulator threaded(swarm(threads));
    const SimulationRecord record = threaded.run();
    std::printf("%d threads: %s the one-thread record\n", threads,
                same_record(record, reference) ? "same as" : "DIFFERS from");
    CHECK(same_record(record, reference));
  }
  // A changed seed does change the record: the comparison can fail.
  SimulationConfig reseeded = swarm(2);
  reseeded.seed = 2;
  LockstepSimulator other(reseeded);
  CHECK(!same_record(other.run(), reference));

  // advance() runs each vehicle through the steps up to the next law tick before the next vehicle:
  // the same bits as one step() at a time for every vehicle, whatever the chunks and the threads.
  LockstepSimulator stepped(swarm(1));
  for (int step = 0; step < 2000; ++step) stepped.step();
  for (const int threads : {1, 3}) {
    LockstepSimulator advanced(swarm(threads));
    const std::uint64_t chunks[] = {1, 7, 50, 13, 333, 49, 1, 1000, 546};
    for (const std::uint64_t chunk : chunks) advanced.advance(chunk);
    CHECK(advanced.step_count() == stepped.step_count());
    bool same_states = true;
    for (int i = 0; i < 60; ++i) {
      same_states = same_states && same_state_bits(advanced.vehicle_state(i), stepped.vehicle_state(i));
    }
    std::printf("advance() in chunks on %d thread(s): %s step() one at a time\n", threads,
                same_states ? "same as" : "DIFFERS from");
    CHECK(same_states);
  }
  CHECK((stepped.vehicle_state(0).position - swarm(1).initial_positions[0]).norm() > 0.5);

  LockstepSimulator threaded(swarm(2));
  for (int step = 0; step < 1000; ++step) threaded.step();
  long long allocations = 0;
  {
    pigeon_test::AllocationCountingScope scope;
    for (int step = 0; step < 2000; ++step) threaded.step();
    allocations = scope.allocations();
  }
  std::printf("2 threads: %lld allocations over 2000 steps\n", allocations);
  CHECK(allocations == 0);

  for (const int threads : {1, 2, 5}) {
    StepThreadPool pool(threads);
    CHECK(pool.threads() == threads);
    for (const int count : {0, 1, 3, 64, 1001}) {
      std::vector<int> visits(static_cast<std::size_t>(count), 0);
      auto visit = [&visits](int begin, int end) {
        for (int k = begin; k < end; ++k) ++visits[k];
      };
      for (int repeat = 0; repeat < 50; ++repeat) pool.run(count, visit);
      bool every_index_fifty_times = true;
      for (const int times : visits) every_index_fifty_times = every_index_fifty_times && times == 50;
      CHECK(every_index_fifty_times);
    }
  }
  return pigeon_test::test_exit_code();
}
