// The plant and vehicle runtimes flown together in one process on a simulated clock, through
// their encoded messages: the formation forms and crosses the parked quadrotors as in the lockstep
// simulator; sensor silence starts the failsafe (hold, then descend), which the sensors' return ends
// during the hold but not once descending; a vehicle at speed holds where braking stops it; a dead
// vehicle's motors go
// stale at the plant (hold, then safe descent) while the others fly on; COMMAND land lands; the
// plant ends the flight with COMMAND stop; bad neighbour messages change nothing but counters.
#include <cmath>
#include <cstdio>
#include <vector>

#include "pigeon/lcm_codec.hpp"
#include "pigeon/lockstep_simulator.hpp"
#include "pigeon_msgs/command_t.hpp"
#include "pigeon_msgs/neighbour_state_t.hpp"
#include "runtime_test_support.hpp"
#include "test_support.hpp"

using namespace pigeon;
using pigeon_test::InProcessSwarm;

namespace {

double formation_error(PlantRuntime& plant, const FormationReference& reference) {
  double sum = 0.0;
  for (int i = 0; i < plant.vehicle_count(); ++i) {
    sum += (plant.vehicle_state(i).position - reference.reference(i, plant.flight_time()).position).norm();
  }
  return sum / plant.vehicle_count();
}

// How fast a vehicle came down onto the ground, by the plant's ground truth at every 1 ms step down
// to contact (the ground stops it at z = 0): the impact speed from the last step in the air, as if
// it fell freely from there, and the largest vertical speed of the descent before it.
struct TouchdownWatch {
  int vehicle;
  double impact_speed = -1.0;  // m/s, -1: not on the ground (yet)
  double fastest_descent = 0.0;
  double last_height = 0.0, last_vertical_speed = 0.0;
  bool airborne = false;

  void operator()(PlantRuntime& plant) {
    const QuadrotorState& state = plant.vehicle_state(vehicle);
    if (state.position.z() > 0.0) {
      airborne = true;
      last_height = state.position.z();
      last_vertical_speed = state.velocity.z();
      fastest_descent = std::fmax(fastest_descent, -last_vertical_speed);
    } else if (airborne && impact_speed < 0.0) {
      impact_speed = std::sqrt(last_vertical_speed * last_vertical_speed + 2.0 * kGravity * last_height);
    }
  }
};

double minimum_clearance(const ObstacleField& obstacles, const Vector3& position) {
  return obstacles.count() > 0 ? obstacles.minimum_clearance(position) : 1e9;
}

void formation_matches_lockstep() {
  const SimulationConfig config = pigeon_test::four_square_config(30.0);
  InProcessSwarm swarm(config);
  const FormationReference reference(config.formation);
  ObstacleField obstacles(config.obstacles);
  double smallest_separation = 1e9, smallest_clearance = 1e9;
  swarm.run_until(30.0, [&] {
    smallest_separation = std::fmin(smallest_separation, pigeon_test::minimum_separation(swarm.plant()));
    for (int i = 0; i < 4; ++i) {
      smallest_clearance =
          std::fmin(smallest_clearance, minimum_clearance(obstacles, swarm.plant().vehicle_state(i).position));
    }
  });
  const double runtime_error = formation_error(swarm.plant(), reference);

  LockstepSimulator lockstep(config);
  double lockstep_separation = 1e9, lockstep_clearance = 1e9;
  while (lockstep.time() < 30.0 - 1e-9) {
    lockstep.step();
    for (int i = 0; i < 4; ++i) {
      for (int j = i + 1; j < 4; ++j) {
        lockstep_separation = std::fmin(
            lockstep_separation, (lockstep.vehicle_state(i).position - lockstep.vehicle_state(j).position).norm());
      }
      lockstep_clearance =
          std::fmin(lockstep_clearance, minimum_clearance(obstacles, lockstep.vehicle_state(i).position));
    }
  }
  double lockstep_error = 0.0;
  for (int i = 0; i < 4; ++i) {
    lockstep_error +=
        (lockstep.vehicle_state(i).position - reference.reference(i, lockstep.time()).position).norm() / 4.0;
  }
  std::printf("runtime: formation error %.3f m, min separation %.3f m, min clearance %.3f m\n", runtime_error,
              smallest_separation, smallest_clearance);
  std::printf("lockstep: formation error %.3f m, min separation %.3f m, min clearance %.3f m\n", lockstep_error,
              lockstep_separation, lockstep_clearance);
  CHECK(swarm.plant().flight_state() == FlightState::Flying || swarm.plant().flight_state() == FlightState::Ended);
  CHECK_NEAR(swarm.plant().flight_time(), 30.0, 0.002);
  // The harness is deterministic (a simulated clock); runtime and lockstep differ by the messages'
  // timing. Measured: error 0.013 against 0.033 m, separation 4.647 m in both, clearance 1.344
  // against 1.350 m; the tolerances are 1.5-3x those differences.
  CHECK(runtime_error < 0.05);
  CHECK_NEAR(runtime_error, lockstep_error, 0.03);
  CHECK_NEAR(smallest_separation, lockstep_separation, 0.01);
  CHECK_NEAR(smallest_clearance, lockstep_clearance, 0.02);
  CHECK(smallest_separation >= 0.5);
  CHECK(smallest_clearance > 0.0);
  for (int i = 0; i < 4; ++i) {
    CHECK(swarm.vehicle(i).mode() == VehicleMode::Formation);
    CHECK(swarm.plant().stale_motor_episodes(i) == 0);
    CHECK(swarm.vehicle(i).neighbours().counters().rejected() == 0);
  }
}

void sensor_silence_recovers_during_hold() {
  InProcessSwarm swarm(pigeon_test::four_square_config(40.0));
  swarm.run_until(4.0);
  CHECK(swarm.vehicle(2).mode() == VehicleMode::Formation);
  const Vector3 before_cut = swarm.plant().vehicle_state(2).position;
  swarm.cut_sensors(2, true);
  swarm.run_until(4.09);
  CHECK(swarm.vehicle(2).mode() == VehicleMode::Formation);  // 90 ms of silence: not yet
  swarm.run_until(4.12);
  CHECK(swarm.vehicle(2).mode() == VehicleMode::FailsafeHold);
  CHECK(swarm.vehicle(2).sensor_silence_episodes() == 1);
  swarm.run_until(4.15);
  swarm.cut_sensors(2, false);  // back: held closed-loop until 0.5 s of fresh samples, then formation
  double largest_drift = 0.0;
  swarm.run_until(4.6, [&] {
    largest_drift = std::fmax(largest_drift, (swarm.plant().vehicle_state(2).position - before_cut).norm());
  });
  std::printf("failsafe: held within %.2f m of the last position\n", largest_drift);
  CHECK(largest_drift < 0.15);  // measured 0.07 m
  CHECK(swarm.vehicle(2).mode() == VehicleMode::FailsafeHold);
  CHECK(swarm.vehicle(2).failsafe_recoveries() == 0);
  swarm.run_until(4.7);
  CHECK(swarm.vehicle(2).mode() == VehicleMode::Formation);
  CHECK(swarm.vehicle(2).failsafe_recoveries() == 1);
  const FormationReference reference(pigeon_test::four_square_config().formation);
  swarm.run_until(8.0);
  const double error =
      (swarm.plant().vehicle_state(2).position - reference.reference(2, swarm.plant().flight_time()).position).norm();
  std::printf("failsafe: back in its slot within %.3f m\n", error);
  CHECK(error < 0.1);  // measured 0.037 m
  CHECK(swarm.vehicle(2).sensor_silence_episodes() == 1);
}

void sensor_silence_latches_once_descending() {
  InProcessSwarm swarm(pigeon_test::four_square_config(40.0));
  swarm.run_until(4.0);
  const Vector3 before_cut = swarm.plant().vehicle_state(2).position;
  swarm.cut_sensors(2, true);
  swarm.run_until(4.12);
  CHECK(swarm.vehicle(2).mode() == VehicleMode::FailsafeHold);
  // A flaky link: back for 0.3 s, then silent for 0.15 s, again and again. Never long enough to be
  // trusted, but the vehicle holds closed-loop most of the time.
  std::uint64_t silences = 1;
  for (double t = 4.12; t < 5.5; ++silences) {
    swarm.cut_sensors(2, false);
    swarm.run_until(t += 0.3);
    CHECK(swarm.vehicle(2).mode() == VehicleMode::FailsafeHold);
    swarm.cut_sensors(2, true);
    swarm.run_until(t += 0.15);
  }
  CHECK(swarm.vehicle(2).sensor_silence_episodes() == silences);
  swarm.run_until(6.2);  // 2 s after the hold began (the flicker does not restart it): descending
  CHECK(swarm.vehicle(2).mode() == VehicleMode::FailsafeDescend);
  swarm.cut_sensors(2, false);  // back for good, but the descent has started: latched
  swarm.run_until(6.4);
  const double z_at_descent = swarm.plant().vehicle_state(2).position.z();
  swarm.run_until(8.4);
  CHECK(swarm.vehicle(2).mode() == VehicleMode::FailsafeDescend);
  CHECK(swarm.vehicle(2).failsafe_recoveries() == 0);
  const double descended = z_at_descent - swarm.plant().vehicle_state(2).position.z();
  std::printf("failsafe: descended %.2f m in 2 s\n", descended);
  CHECK_NEAR(descended, 1.0, 0.2);  // 0.5 m/s for 2 s; measured 1.07 m
  double worst_error_of_others = 0.0;
  const FormationReference reference(pigeon_test::four_square_config().formation);
  TouchdownWatch touchdown{2};
  swarm.run_until(15.0, [&] {
    touchdown(swarm.plant());
    for (int i : {0, 1, 3}) {
      const double error =
          (swarm.plant().vehicle_state(i).position - reference.reference(i, swarm.plant().flight_time()).position)
              .norm();
      worst_error_of_others = std::fmax(worst_error_of_others, error);
    }
  });
  // The landing vehicle says it left the formation: its neighbours do not follow it down.
  std::printf("failsafe: the others stayed within %.2f m of their slots\n", worst_error_of_others);
  CHECK(worst_error_of_others < 0.15);  // measured 0.05 m
  CHECK(swarm.vehicle(2).mode() == VehicleMode::Landed);
  // Closed loop down to the ground, motors off only on it: a controlled touchdown (before the land
  // detector, the motors went off at 0.1 m and the vehicle fell the rest, 1.4 m/s at contact).
  std::printf("failsafe: touched down at %.2f m/s (fastest descent %.2f m/s)\n", touchdown.impact_speed,
              touchdown.fastest_descent);
  CHECK(touchdown.impact_speed >= 0.0 && touchdown.impact_speed <= 1.0);  // measured 0.51 m/s
  CHECK(touchdown.fastest_descent <= 1.0);
  CHECK(swarm.plant().vehicle_state(2).position.z() == 0.0);
  const double landing_offset = (swarm.plant().vehicle_state(2).position.head<2>() - before_cut.head<2>()).norm();
  std::printf("failsafe: landed %.2f m from where the sensors failed\n", landing_offset);
  CHECK(landing_offset < 0.1);  // measured 0.02 m
  CHECK(swarm.vehicle(0).mode() == VehicleMode::Formation);
  CHECK(swarm.vehicle(2).sensor_silence_episodes() == silences);
}

void dead_vehicle_goes_to_safe_descent_and_the_others_fly_on() {
  InProcessSwarm swarm(pigeon_test::four_square_config(40.0));
  swarm.run_until(8.0);
  swarm.kill(3);
  const double rate_at_kill = swarm.plant().vehicle_state(3).body_rates.norm();
  double largest_rate = rate_at_kill;
  const auto watch_rate = [&] {
    largest_rate = std::fmax(largest_rate, swarm.plant().vehicle_state(3).body_rates.norm());
  };
  swarm.run_until(8.04, watch_rate);
  CHECK(swarm.plant().motor_state(3) == MotorCommandState::Fresh);
  swarm.run_until(8.1, watch_rate);
  CHECK(swarm.plant().motor_state(3) == MotorCommandState::HoldingLast);
  swarm.run_until(8.3, watch_rate);
  CHECK(swarm.plant().motor_state(3) == MotorCommandState::SafeDescent);
  // Holding puts the last command's collective on all four motors: no torque held open loop past
  // the 50 ms a command stays fresh and the motors' lag (measured 0.114 -> 0.253 rad/s; held motor
  // by motor, 0.114 -> 0.657 rad/s).
  std::printf("dead vehicle: body rate %.3f rad/s at the kill, at most %.3f rad/s in the hold\n", rate_at_kill,
              largest_rate);
  CHECK(largest_rate < rate_at_kill + 0.25);
  CHECK(swarm.plant().stale_motor_episodes(3) == 1);
  const double z_start = swarm.plant().vehicle_state(3).position.z();
  double smallest_separation = 1e9;
  swarm.run_until(20.0, [&] {
    smallest_separation = std::fmin(smallest_separation, pigeon_test::minimum_separation(swarm.plant()));
  });
  std::printf("dead vehicle: fell %.2f m, min separation %.2f m\n",
              z_start - swarm.plant().vehicle_state(3).position.z(), smallest_separation);
  CHECK(swarm.plant().vehicle_state(3).position.z() < z_start - 1.0);
  CHECK(smallest_separation >= 0.5);
  for (int i = 0; i < 3; ++i) {
    CHECK(swarm.vehicle(i).mode() == VehicleMode::Formation);
    CHECK(swarm.plant().stale_motor_episodes(i) == 0);
  }
}

// Killed and started again mid-flight: its neighbours hear the new run (its sequence restarts at 0
// with a later start time), the plant takes its motor commands at once (the same ordering by start
// time and sequence), and it flies back into the formation without ever dropping out of the sky.
void a_restarted_vehicle_is_heard_again_and_rejoins() {
  InProcessSwarm swarm(pigeon_test::four_square_config(40.0));
  const FormationReference reference(pigeon_test::four_square_config().formation);
  swarm.run_until(8.0);
  swarm.kill(3);
  swarm.run_until(8.15);
  CHECK(swarm.plant().motor_state(3) == MotorCommandState::HoldingLast);
  const std::uint64_t rejected_before = swarm.plant().motor_commands_rejected(3);
  const double restart_time = swarm.time();
  swarm.restart(3);
  double smallest_separation = 1e9, lowest_altitude = 1e9, largest_slot_error = 0.0, fresh_again_at = -1.0;
  swarm.run_until(20.0, [&] {
    smallest_separation = std::fmin(smallest_separation, pigeon_test::minimum_separation(swarm.plant()));
    const Vector3& truth = swarm.plant().vehicle_state(3).position;
    lowest_altitude = std::fmin(lowest_altitude, truth.z());
    largest_slot_error =
        std::fmax(largest_slot_error, (truth - reference.reference(3, swarm.plant().flight_time()).position).norm());
    if (fresh_again_at < 0.0 && swarm.plant().motor_state(3) == MotorCommandState::Fresh) {
      fresh_again_at = swarm.time();
    }
  });
  const std::uint64_t rejected_after = swarm.plant().motor_commands_rejected(3) - rejected_before;
  NeighbourReport heard;
  for (int i = 0; i < 3; ++i) {
    CHECK(swarm.vehicle(i).neighbours().counters().sender_restarts == 1);
    CHECK(swarm.vehicle(i).neighbours().latest(3, &heard));
    CHECK(heard.sequence < 300 && swarm.plant().flight_time() - heard.flight_time < 0.1);
    CHECK(swarm.vehicle(i).mode() == VehicleMode::Formation);
  }
  CHECK(swarm.vehicle(3).mode() == VehicleMode::Formation);
  CHECK(swarm.plant().motor_state(3) == MotorCommandState::Fresh);
  const double distance_to_slot =
      (swarm.plant().vehicle_state(3).position - reference.reference(3, swarm.plant().flight_time()).position).norm();
  std::printf(
      "restarted vehicle: %llu motor commands rejected after the restart, motors fresh %.3f s after it, "
      "lowest altitude %.3f m, largest slot error %.3f m, %.3f m from its slot at 20 s, min separation %.2f m\n",
      static_cast<unsigned long long>(rejected_after), fresh_again_at - restart_time, lowest_altitude,
      largest_slot_error, distance_to_slot, smallest_separation);
  // Its first command of the new run is taken: nothing is refused. Measured (the harness is
  // deterministic: the same figures on every run): 0 rejected, fresh 0.003 s after the restart (its
  // first rate step), lowest altitude 1.979 m (it flew at 2.0 m), largest slot error 0.069 m (at
  // 20 s, as the formation nears the parked quadrotors; 0.01-0.04 m before). A plant that ignores
  // the start time refused 2 000 commands, fresh only 8.003 s later, the vehicle on the ground
  // (0.000 m) and 3.244 m from its slot.
  CHECK(rejected_after == 0);
  CHECK(fresh_again_at >= 0.0 && fresh_again_at - restart_time <= 0.1);
  CHECK(swarm.plant().stale_motor_episodes(3) == 1);  // the kill's, and no other
  CHECK(lowest_altitude > 1.9);                       // measured 1.979 m
  CHECK(largest_slot_error < 0.15);                   // measured 0.069 m, about half the bound
  CHECK(distance_to_slot < 0.15);                     // measured 0.069 m
  CHECK(smallest_separation >= 0.5);
}

// The machine stops for 300 ms, plant and vehicles together (as a virtual machine's host was seen
// to do): no sample went missing while a vehicle ran, so no vehicle enters the failsafe.
void a_machine_that_stops_altogether_is_no_sensor_silence() {
  InProcessSwarm swarm(pigeon_test::four_square_config(40.0));
  swarm.run_until(8.0);
  swarm.freeze(0.3);
  swarm.run_until(12.0);
  for (int i = 0; i < 4; ++i) {
    CHECK(swarm.vehicle(i).mode() == VehicleMode::Formation);
    CHECK(swarm.vehicle(i).sensor_silence_episodes() == 0);
  }
}

void land_command_lands_and_the_plant_stops_the_flight() {
  InProcessSwarm swarm(pigeon_test::four_square_config(12.0));
  swarm.run_until(3.0);
  pigeon_msgs::command_t land{};
  land.command = pigeon_msgs::command_t::LAND;
  land.target_id = 1;
  std::vector<unsigned char> bytes(static_cast<std::size_t>(land.getEncodedSize()));
  encode_message(land, bytes.data(), static_cast<int>(bytes.size()));
  swarm.inject(kCommandChannel, bytes.data(), static_cast<int>(bytes.size()));
  swarm.run_until(3.01);
  CHECK(swarm.vehicle(1).mode() == VehicleMode::Landing);
  CHECK(swarm.vehicle(0).mode() == VehicleMode::Formation);
  TouchdownWatch touchdown{1};
  double landed_at = -1.0, touched_at = -1.0;
  swarm.run_until(11.0, [&] {
    touchdown(swarm.plant());
    if (touched_at < 0.0 && touchdown.impact_speed >= 0.0) touched_at = swarm.time();
    if (landed_at < 0.0 && swarm.vehicle(1).mode() == VehicleMode::Landed) landed_at = swarm.time();
  });
  CHECK(swarm.vehicle(1).mode() == VehicleMode::Landed);
  std::printf("land: touched down at %.2f m/s at t = %.2f s, motors off at %.2f s\n", touchdown.impact_speed,
              touched_at, landed_at);
  CHECK(touchdown.impact_speed >= 0.0 && touchdown.impact_speed <= 1.0);  // measured 0.51 m/s
  CHECK(touched_at > 0.0 && landed_at > touched_at);  // the motors go off on the ground, not above it
  CHECK(!swarm.plant().finished());
  CHECK(!swarm.vehicle(0).stop_requested());
  swarm.run_until(12.2);
  CHECK(swarm.plant().flight_state() == FlightState::Ended);
  CHECK(swarm.plant().finished());
  CHECK_NEAR(swarm.plant().flight_time(), 12.0, 1e-9);
  for (int i = 0; i < 4; ++i) CHECK(swarm.vehicle(i).stop_requested());
}

// Runs a short flight, optionally feeding vehicle 0 bad neighbour messages from t = 2 s on.
std::vector<Vector3> fly_with_bad_messages(bool inject, NeighbourCounters* counters) {
  InProcessSwarm swarm(pigeon_test::four_square_config(8.0));
  swarm.keep_neighbour_payloads(true);
  std::vector<unsigned char> garbage(40, 0xAB);
  long long step = 0;
  swarm.run_until(8.0, [&] {
    if (!inject || swarm.time() < 2.0 || ++step % 37 != 0) return;
    // The last message vehicle 1 sent.
    const auto& heard = swarm.neighbour_payloads();
    pigeon_msgs::neighbour_state_t message{};
    std::size_t index = heard.size();
    do {
      --index;
      decode_message(&message, heard[index].data(), static_cast<int>(heard[index].size()));
    } while (message.sender_id != 1 && index > 0);
    std::vector<unsigned char> bytes(static_cast<std::size_t>(message.getEncodedSize()));
    auto send = [&](const pigeon_msgs::neighbour_state_t& m) {
      encode_message(m, bytes.data(), static_cast<int>(bytes.size()));
      swarm.inject(kNeighbourStateChannel, bytes.data(), static_cast<int>(bytes.size()));
    };
    pigeon_msgs::neighbour_state_t bad = message;
    bad.position[1] = std::nan("");
    bad.sequence += 1000000;  // would be accepted if it were finite
    send(bad);
    bad = message;
    bad.sender_id = 17;
    send(bad);
    send(message);  // the very message just delivered: a duplicate
    bad = message;
    bad.sequence -= 3;
    send(bad);
    bad = message;
    bad.auth_tag_length = 99;
    send(bad);
    swarm.inject(kNeighbourStateChannel, garbage.data(), static_cast<int>(garbage.size()));
    swarm.inject(kNeighbourStateChannel, heard[index].data(), 20);  // truncated
  });
  *counters = swarm.vehicle(0).neighbours().counters();
  std::vector<Vector3> positions;
  for (int i = 0; i < 4; ++i) positions.push_back(swarm.plant().vehicle_state(i).position);
  return positions;
}

void bad_neighbour_messages_change_nothing_but_counters() {
  NeighbourCounters clean_counters, dirty_counters;
  const std::vector<Vector3> clean = fly_with_bad_messages(false, &clean_counters);
  const std::vector<Vector3> dirty = fly_with_bad_messages(true, &dirty_counters);
  for (int i = 0; i < 4; ++i) CHECK((clean[i] - dirty[i]).norm() == 0.0);
  CHECK(clean_counters.rejected() == 0);
  CHECK(dirty_counters.non_finite > 100);
  CHECK(dirty_counters.unknown_sender == dirty_counters.non_finite);
  CHECK(dirty_counters.duplicate == dirty_counters.non_finite);
  CHECK(dirty_counters.older_sequence == dirty_counters.non_finite);
  CHECK(dirty_counters.malformed == 3 * dirty_counters.non_finite);
  CHECK(dirty_counters.accepted == clean_counters.accepted);
}

// The link-loss failsafe of a vehicle at speed: the square flies along +x at 1.5 m/s, and vehicle
// 2 (its rear, no one behind it) heard the station once, at t = 1 s. Silent for 5 s, it holds
// where braking at the filter's a_b (2.5 m/s^2) stops it, 1.5^2 / 5 = 0.45 m on, closed loop:
// it comes to rest there without going past it and back, and after its 3 s of hold descends
// from there.
void a_vehicle_at_speed_holds_where_braking_stops_it() {
  SimulationConfig config = pigeon_test::four_square_config(16.0);
  config.obstacles.clear();
  config.formation.centre_velocity = Vector3(1.5, 0.0, 0.0);
  config.formation.centre_start_time = 1.0;
  InProcessSwarm swarm(config);
  swarm.run_until(1.0);
  pigeon_msgs::command_t alive{};
  alive.sender_id = -1;
  alive.command = pigeon_msgs::command_t::ALIVE;
  alive.target_id = -1;
  alive.version = 3;
  alive.utime = pigeon_test::at(1.0).utime;
  const std::vector<unsigned char> bytes = pigeon_test::encoded(alive);
  swarm.vehicle(2).receive_command(bytes.data(), static_cast<int>(bytes.size()), pigeon_test::at(1.0).utime);
  double hold_start = -1.0;
  Vector3 start_position = Vector3::Zero(), start_velocity = Vector3::Zero();
  swarm.run_until(7.0, [&] {
    if (hold_start < 0.0 && swarm.vehicle(2).mode() == VehicleMode::FailsafeHold) {
      hold_start = swarm.time();
      start_position = swarm.plant().vehicle_state(2).position;
      start_velocity = swarm.plant().vehicle_state(2).velocity;
    }
  });
  CHECK(hold_start > 6.0 && hold_start < 6.1);
  CHECK(swarm.vehicle(2).station_silence_episodes() == 1);
  const double speed = start_velocity.head<2>().norm();
  const Vector2 stop = start_position.head<2>() + start_velocity.head<2>() * speed / (2.0 * 2.5);
  double farthest = 0.0;
  swarm.run_until(hold_start + 2.9, [&] {
    farthest =
        std::fmax(farthest, (swarm.plant().vehicle_state(2).position.head<2>() - start_position.head<2>()).norm());
  });
  CHECK(swarm.vehicle(2).mode() == VehicleMode::FailsafeHold);
  const QuadrotorState held = swarm.plant().vehicle_state(2);
  const double off_stop = (held.position.head<2>() - stop).norm();
  const double travelled = (held.position.head<2>() - start_position.head<2>()).norm();
  std::printf(
      "failsafe at %.2f m/s: held %.3f m from the braking point (%.2f m on), %.3f m/s, went at most %.3f m past\n",
      speed, off_stop, (stop - start_position.head<2>()).norm(), held.velocity.head<2>().norm(), farthest - travelled);
  CHECK(speed > 1.3);
  // Measured 0.039 m off the braking point, 0.13 m past it at most (the cascade's lag); holding
  // where the hold began, it went 0.34 m past that point and came back, 0.44 m off the braking point.
  CHECK(off_stop < 0.15);
  CHECK(held.velocity.head<2>().norm() < 0.1);
  CHECK(farthest - travelled < 0.2);
  swarm.run_until(hold_start + 5.0);
  CHECK(swarm.vehicle(2).mode() == VehicleMode::FailsafeDescend);
  const Vector3 descending = swarm.plant().vehicle_state(2).position;
  std::printf("failsafe at speed: descending %.3f m from the braking point, at %.2f m\n",
              (descending.head<2>() - stop).norm(), descending.z());
  CHECK((descending.head<2>() - stop).norm() < 0.15);  // measured 0.045 m
  CHECK(descending.z() < held.position.z() - 0.5);
}

}  // namespace

int main() {
  formation_matches_lockstep();
  sensor_silence_recovers_during_hold();
  sensor_silence_latches_once_descending();
  a_vehicle_at_speed_holds_where_braking_stops_it();
  dead_vehicle_goes_to_safe_descent_and_the_others_fly_on();
  a_restarted_vehicle_is_heard_again_and_rejoins();
  a_machine_that_stops_altogether_is_no_sensor_silence();
  land_command_lands_and_the_plant_stops_the_flight();
  bad_neighbour_messages_change_nothing_but_counters();
  return pigeon_test::test_exit_code();
}
