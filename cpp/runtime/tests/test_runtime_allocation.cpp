// After start-up nothing on the runtime's loop paths allocates: the vehicle's law, attitude, rate
// and status steps, the plant's physics and status steps, both receive paths (decoding and
// screening, bad messages included), the failsafe and landing modes, and the loop bookkeeping.
// The swarm harness passes messages by pointer, so everything counted here is the runtimes' own.
#include <functional>
#include <vector>

#include "allocation_counter.hpp"
#include "pigeon/lcm_codec.hpp"
#include "pigeon/periodic_loop.hpp"
#include "pigeon_msgs/command_t.hpp"
#include "runtime_test_support.hpp"
#include "test_support.hpp"

using namespace pigeon;

int main() {
  // The counter counts: an allocation made on purpose moves it.
  const long long before_probe = pigeon_test::allocation_count();
  std::vector<int>* probe = new std::vector<int>(16);
  CHECK(pigeon_test::allocation_count() >= before_probe + 2);
  delete probe;

  pigeon_test::InProcessSwarm swarm(pigeon_test::four_square_config(30.0));
  PeriodicLoop loops[] = {PeriodicLoop("law", kLawLoopHz), PeriodicLoop("attitude", kAttitudeLoopHz),
                          PeriodicLoop("rate", kRateLoopHz)};
  PeriodicLoop physics("physics", 1000.0, MissedDeadlinePolicy::CatchUp);
  const LoopTiming* timings[] = {&loops[0].timing(), &loops[1].timing(), &loops[2].timing()};
  const RealtimeStatus realtime;
  pigeon_msgs::command_t land{};
  land.command = pigeon_msgs::command_t::LAND;
  land.target_id = 2;
  std::vector<unsigned char> land_bytes(static_cast<std::size_t>(land.getEncodedSize()));
  encode_message(land, land_bytes.data(), static_cast<int>(land_bytes.size()));
  const std::vector<unsigned char> garbage(60, 0x5A);

  long long ticks = 0;
  auto bookkeeping = [&] {
    const std::int64_t now_ns = static_cast<std::int64_t>(swarm.time() * 1e9);
    physics.complete(now_ns + 20000, 3000, now_ns + 30000);
    if (++ticks % 4 == 0) loops[2].complete(now_ns + 50000, 8000, now_ns + 70000);
    if (ticks % 1000 == 0) {
      for (int i = 0; i < 4; ++i) swarm.vehicle(i).status_step(pigeon_test::at(swarm.time()), timings, 3, realtime);
      swarm.plant().status_step(pigeon_test::at(swarm.time()), physics.timing(), realtime);
    }
  };
  const std::function<void()> after_each_step = bookkeeping;  // built once: std::function allocates
  swarm.run_until(3.0, after_each_step);                      // warm-up: every message type has been sent and heard
  for (int i = 0; i < 4; ++i) CHECK(swarm.vehicle(i).mode() == VehicleMode::Formation);

  const long long before = pigeon_test::allocation_count();
  swarm.run_until(6.0, after_each_step);
  swarm.cut_sensors(1, true);  // vehicle 1: failsafe, recovered from during the hold
  swarm.inject(kCommandChannel, land_bytes.data(), static_cast<int>(land_bytes.size()));  // vehicle 2: landing
  swarm.inject(kNeighbourStateChannel, garbage.data(), static_cast<int>(garbage.size()));
  swarm.vehicle(0).receive_sensors(garbage.data(), static_cast<int>(garbage.size()), swarm.time());
  swarm.run_until(6.3, after_each_step);
  swarm.cut_sensors(1, false);
  swarm.run_until(7.0, after_each_step);
  swarm.cut_sensors(1, true);  // vehicle 1 again, now until it descends
  swarm.kill(3);               // the plant's stale-command path
  swarm.run_until(9.3, after_each_step);
  swarm.cut_sensors(1, false);
  swarm.run_until(16.0, after_each_step);
  const long long allocations = pigeon_test::allocation_count() - before;
  std::printf("allocations in 13 s of four vehicles and the plant: %lld\n", allocations);
  CHECK(allocations == 0);

  // The paths above were taken.
  CHECK(swarm.vehicle(1).mode() == VehicleMode::FailsafeDescend || swarm.vehicle(1).mode() == VehicleMode::Landed);
  CHECK(swarm.vehicle(1).failsafe_recoveries() == 1 && swarm.vehicle(1).sensor_silence_episodes() == 2);
  CHECK(swarm.vehicle(2).mode() == VehicleMode::Landing || swarm.vehicle(2).mode() == VehicleMode::Landed);
  CHECK(swarm.vehicle(0).mode() == VehicleMode::Formation);
  CHECK(swarm.plant().motor_state(3) == MotorCommandState::SafeDescent);
  CHECK(swarm.vehicle(0).neighbours().counters().malformed == 1);
  CHECK(swarm.vehicle(0).sensor_samples_rejected() == 1);
  CHECK(loops[2].timing().periods > 3000);
  return pigeon_test::test_exit_code();
}
