// Every edge of the vehicle's mode state machine, driven tick by tick with plain values: waiting to
// formation, the failsafe hold on sensor silence (counted in ticks) at the point where braking
// stops the vehicle, and its end after fresh samples, the latched descent, landing on command in
// each mode, landing completion, the set-point of each mode, rejection of non-finite input and of
// bad parameters, and an update() that never allocates. The link-loss failsafe and the blind
// descent: test_vehicle_mode_link_loss.cpp.
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "allocation_counter.hpp"
#include "pigeon/vehicle_mode_logic.hpp"
#include "test_support.hpp"
#include "vehicle_mode_driver.hpp"

using namespace pigeon;
using namespace pigeon_test;

namespace {

void waiting_to_formation() {
  ModeDriver driver;
  // No sample ever: waiting, motors at hover with the cascade held in reset, not fresh.
  VehicleModeOutput output = driver.tick(false, 0.0);
  CHECK(output.mode == VehicleMode::Waiting && output.motors == VehicleMotorDemand::WaitingHover);
  CHECK(!output.sensors_fresh && !output.entered_formation && !driver.logic.flies_closed_loop());
  // Samples, but the plant's flight has not started: still waiting.
  output = driver.tick(true, 0.004);
  CHECK(output.mode == VehicleMode::Waiting && output.sensors_fresh &&
        output.motors == VehicleMotorDemand::WaitingHover);
  // The plant flies, but the samples stopped 25 ticks ago: still waiting, and no silence is counted.
  driver.ticks(kSilenceTicks, false);
  driver.inputs.plant_flying = true;
  output = driver.ticks(1, false);
  CHECK(output.mode == VehicleMode::Waiting && !output.sensors_fresh);
  CHECK(driver.logic.sensor_silence_episodes() == 0);
  // A fresh sample of a flying plant: formation, entered once.
  output = driver.ticks(1, true);
  CHECK(output.mode == VehicleMode::Formation && output.entered_formation);
  CHECK(output.motors == VehicleMotorDemand::ClosedLoop && driver.logic.flies_closed_loop());
  output = driver.ticks(1, true);
  CHECK(output.mode == VehicleMode::Formation && !output.entered_formation);
}

void land_command_while_waiting_waits_for_the_flight() {
  ModeDriver driver;
  driver.inputs.land_commanded = true;
  CHECK(driver.tick(true, 0.0).mode == VehicleMode::Waiting);
  driver.inputs.plant_flying = true;
  VehicleModeOutput output = driver.ticks(1, true);
  CHECK(output.mode == VehicleMode::Formation && output.entered_formation);
  // The command stays latched: the next tick lands where the vehicle is.
  driver.inputs.sensor_position = Vector3(3.0, 4.0, 1.5);
  CHECK(driver.ticks(1, true).mode == VehicleMode::Landing);
}

void formation_stays_while_samples_come() {
  ModeDriver driver = in_formation();
  // 24 ticks without a new sample are still fresh; the plant's state no longer matters.
  driver.inputs.plant_flying = false;
  VehicleModeOutput output = driver.ticks(kSilenceTicks - 1, false);
  CHECK(output.mode == VehicleMode::Formation && output.sensors_fresh &&
        output.motors == VehicleMotorDemand::ClosedLoop);
  output = driver.ticks(1, true);
  CHECK(output.mode == VehicleMode::Formation);
  output = driver.ticks(200, true);
  CHECK(output.mode == VehicleMode::Formation && driver.logic.sensor_silence_episodes() == 0);
}

void formation_to_failsafe_hold_on_silence() {
  ModeDriver driver = in_formation();
  driver.ticks(kSilenceTicks - 1, false);
  CHECK(driver.logic.mode() == VehicleMode::Formation);
  driver.inputs.sensor_position = Vector3(1.5, -2.5, 2.25);  // the last sample's, as the runtime passes it
  driver.inputs.sensor_velocity = Vector3(1.0, -2.0, 0.5);
  const VehicleModeOutput output = driver.ticks(1, false);
  CHECK(output.mode == VehicleMode::FailsafeHold && !output.sensors_fresh);
  CHECK(output.motors == VehicleMotorDemand::BlindHover && !driver.logic.flies_closed_loop());
  CHECK(driver.logic.sensor_silence_episodes() == 1);
  const VehicleModeSetpoint setpoint = driver.logic.law_setpoint(KinematicState(), Vector3(1.0, 1.0, 1.0), 11.0);
  CHECK(!setpoint.follows_formation);
  // Where braking at 2.5 m/s^2 from the last sample's horizontal velocity stops it, v |v| / (2 a),
  // at its height: sqrt(5) m/s, 1 m ahead along it.
  const Vector3 stop = Vector3(1.5, -2.5, 2.25) + Vector3(1.0, -2.0, 0.0) * std::sqrt(5.0) / (2.0 * kBraking);
  CHECK((setpoint.reference.position - stop).norm() < 1e-12);
  CHECK(setpoint.reference.velocity.norm() == 0.0 && setpoint.reference_acceleration.norm() == 0.0);
}

void formation_to_landing_on_command() {
  ModeDriver driver = in_formation();
  driver.inputs.land_commanded = true;
  driver.inputs.sensor_position = Vector3(0.5, 0.25, 2.0);
  const VehicleModeOutput output = driver.tick(true, 12.0);
  CHECK(output.mode == VehicleMode::Landing && output.motors == VehicleMotorDemand::ClosedLoop);
  // Descends at 0.5 m/s from where the command found it.
  const VehicleModeSetpoint setpoint = driver.logic.law_setpoint(KinematicState(), Vector3::Zero(), 13.0);
  CHECK(!setpoint.follows_formation);
  CHECK((setpoint.reference.position - Vector3(0.5, 0.25, 1.5)).norm() < 1e-12);
  CHECK_NEAR(setpoint.reference.velocity.z(), -0.5, 1e-12);
  // Silence while landing is no failsafe: the landing goes on, blind.
  const VehicleModeOutput blind = driver.ticks(kSilenceTicks, false);
  CHECK(blind.mode == VehicleMode::Landing && blind.motors == VehicleMotorDemand::BlindDescent);
  CHECK(driver.logic.sensor_silence_episodes() == 1);
}

void failsafe_hold_to_descent_after_the_hold_time() {
  ModeDriver driver = in_failsafe_hold();
  const double hold_start = driver.inputs.time;
  VehicleModeOutput output = driver.tick(false, hold_start + 1.999);
  CHECK(output.mode == VehicleMode::FailsafeHold);
  output = driver.tick(false, hold_start + 2.0);
  CHECK(output.mode == VehicleMode::FailsafeDescend && output.motors == VehicleMotorDemand::BlindDescent);
  // The descent starts at the hold position, with the hold's time.
  VehicleModeSetpoint setpoint = driver.logic.law_setpoint(KinematicState(), Vector3::Zero(), hold_start + 3.0);
  CHECK((setpoint.reference.position - Vector3(1.0, -2.0, 1.5)).norm() < 1e-12);
  CHECK_NEAR(setpoint.reference.velocity.z(), -0.5, 1e-12);
  // Before the descent's start the set-point does not climb; far later it rests on the floor.
  setpoint = driver.logic.law_setpoint(KinematicState(), Vector3::Zero(), hold_start);
  CHECK_NEAR(setpoint.reference.position.z(), 2.0, 1e-12);
  setpoint = driver.logic.law_setpoint(KinematicState(), Vector3::Zero(), hold_start + 100.0);
  CHECK_NEAR(setpoint.reference.position.z(), VehicleModeParameters().descent_floor_height, 1e-12);
  CHECK(setpoint.reference.velocity.z() == 0.0);
}

void failsafe_hold_recovers_after_fresh_samples() {
  ModeDriver driver = in_failsafe_hold();
  const double hold_start = driver.inputs.time;
  // The samples come back: closed loop at once, formation after 0.5 s of them without a gap.
  VehicleModeOutput output = driver.tick(true, hold_start + 0.5);
  CHECK(output.mode == VehicleMode::FailsafeHold && output.motors == VehicleMotorDemand::ClosedLoop);
  CHECK(driver.logic.flies_closed_loop());
  output = driver.tick(true, hold_start + 0.999);
  CHECK(output.mode == VehicleMode::FailsafeHold);
  output = driver.tick(true, hold_start + 1.0);
  CHECK(output.mode == VehicleMode::Formation && !output.entered_formation);
  CHECK(driver.logic.failsafe_recoveries() == 1 && driver.logic.sensor_silence_episodes() == 1);
  CHECK(driver.logic.law_setpoint(KinematicState(), Vector3::Zero(), hold_start + 1.0).follows_formation);
}

void failsafe_hold_timer_survives_short_returns() {
  ModeDriver driver = in_failsafe_hold();
  const double hold_start = driver.inputs.time;
  // Back for 0.4 s, then silent again: the hold goes on, a second silence is counted.
  driver.tick(true, hold_start + 1.0);
  driver.tick(true, hold_start + 1.4);
  driver.ticks(kSilenceTicks, false);
  CHECK(driver.logic.mode() == VehicleMode::FailsafeHold && driver.logic.sensor_silence_episodes() == 2);
  // Back again at 1.8 s: the hold's 2 s are not restarted, the descent begins at 2 s.
  driver.tick(true, hold_start + 1.8);
  const VehicleModeOutput output = driver.tick(true, hold_start + 2.0);
  CHECK(output.mode == VehicleMode::FailsafeDescend && output.motors == VehicleMotorDemand::ClosedLoop);
  CHECK(driver.logic.failsafe_recoveries() == 0);
}

void failsafe_hold_to_landing_on_command() {
  ModeDriver driver = in_failsafe_hold();
  driver.inputs.land_commanded = true;
  driver.inputs.sensor_position = Vector3(9.0, 9.0, 9.0);  // not where the hold is
  const double now = driver.inputs.time + 0.1;
  const VehicleModeOutput output = driver.tick(false, now);
  CHECK(output.mode == VehicleMode::Landing && output.motors == VehicleMotorDemand::BlindDescent);
  const VehicleModeSetpoint setpoint = driver.logic.law_setpoint(KinematicState(), Vector3::Zero(), now + 1.0);
  CHECK((setpoint.reference.position - Vector3(1.0, -2.0, 1.5)).norm() < 1e-12);
}

void failsafe_descent_is_latched() {
  ModeDriver driver = in_failsafe_hold();
  driver.tick(false, driver.inputs.time + 2.0);
  CHECK(driver.logic.mode() == VehicleMode::FailsafeDescend);
  // Samples back for far longer than the recovery time, and a LAND: the descent goes on.
  driver.inputs.land_commanded = true;
  VehicleModeOutput output = driver.tick(true, driver.inputs.time + 0.1);
  output = driver.tick(true, driver.inputs.time + 5.0);
  CHECK(output.mode == VehicleMode::FailsafeDescend && output.motors == VehicleMotorDemand::ClosedLoop);
  CHECK(driver.logic.failsafe_recoveries() == 0);
}

// The land detector: on fresh samples, low, still and at low thrust for landed_time without a
// break; each condition broken for one tick starts the time again.
void descent_ends_landed_once_low_still_and_at_low_thrust_for_the_landed_time() {
  const VehicleModeParameters defaults;
  const int landed_ticks = static_cast<int>(std::lround(defaults.landed_time * kRateLoopHz));  // 125
  const auto on_the_ground = [&](ModeDriver& driver) {
    driver.inputs.sensor_position.z() = defaults.landed_height;
    driver.inputs.sensor_velocity = Vector3(0.3, -0.3, -defaults.landed_vertical_speed);  // sliding: allowed
    driver.inputs.collective_thrust_fraction = defaults.landed_thrust_fraction;
  };
  for (const bool commanded : {false, true}) {
    ModeDriver driver = in_formation();
    if (commanded) {
      driver.inputs.land_commanded = true;
      driver.ticks(1, true);
    } else {
      driver.ticks(kSilenceTicks, false);
      driver.tick(false, driver.inputs.time + 2.0);
    }
    const VehicleMode descending = commanded ? VehicleMode::Landing : VehicleMode::FailsafeDescend;
    CHECK(driver.logic.mode() == descending);
    // Low, still and at low thrust, but the samples are silent: not known to have landed.
    on_the_ground(driver);
    if (!commanded) CHECK(driver.ticks(landed_ticks + 10, false).mode == descending);
    // Descending past the landed height at the descent speed, the thrust low: in the air.
    driver.inputs.sensor_velocity.z() = -0.5;
    CHECK(driver.ticks(2 * landed_ticks, true).mode == descending);
    // Still, low, but the thrust of a hover: held in the air a few centimetres up.
    on_the_ground(driver);
    driver.inputs.collective_thrust_fraction = 1.0;
    CHECK(driver.ticks(2 * landed_ticks, true).mode == descending);
    // Each condition broken for one tick, just before the time is up, starts it again.
    for (int broken = 0; broken < 3; ++broken) {
      on_the_ground(driver);
      CHECK(driver.ticks(landed_ticks - 2, true).mode == descending);
      if (broken == 0) driver.inputs.sensor_position.z() = std::nextafter(defaults.landed_height, 1.0);
      if (broken == 1) driver.inputs.sensor_velocity.z() = 1.0001 * defaults.landed_vertical_speed;
      if (broken == 2) driver.inputs.collective_thrust_fraction = std::nextafter(defaults.landed_thrust_fraction, 1.0);
      CHECK(driver.ticks(1, true).mode == descending);
    }
    // Then landed_time on the ground without a break: landed, motors off.
    on_the_ground(driver);
    CHECK(driver.ticks(landed_ticks - 2, true).mode == descending);
    const VehicleModeOutput output = driver.ticks(4, true);
    CHECK(output.mode == VehicleMode::Landed && output.motors == VehicleMotorDemand::Off);
    CHECK(!driver.logic.flies_closed_loop() && !driver.logic.blind_disarmed());
  }
  // A thrust or a velocity that is not finite is no ground contact.
  ModeDriver driver = in_formation();
  driver.inputs.land_commanded = true;
  driver.ticks(1, true);
  on_the_ground(driver);
  driver.inputs.collective_thrust_fraction = std::numeric_limits<double>::quiet_NaN();
  CHECK(driver.ticks(2 * landed_ticks, true).mode == VehicleMode::Landing);
  driver.inputs.collective_thrust_fraction = 0.5;
  driver.inputs.sensor_velocity.z() = std::numeric_limits<double>::infinity();
  CHECK(driver.ticks(2 * landed_ticks, true).mode == VehicleMode::Landing);
}

void landed_stays_landed() {
  ModeDriver driver = in_formation();
  driver.inputs.land_commanded = true;
  driver.ticks(1, true);
  driver.inputs.sensor_position.z() = 0.0;
  driver.inputs.collective_thrust_fraction = 0.75;
  driver.ticks(200, true);
  CHECK(driver.logic.mode() == VehicleMode::Landed);
  driver.inputs.sensor_position.z() = 3.0;
  CHECK(driver.ticks(300, false).mode == VehicleMode::Landed);
  driver.inputs.land_commanded = false;
  const VehicleModeOutput output = driver.ticks(300, true);
  CHECK(output.mode == VehicleMode::Landed && output.motors == VehicleMotorDemand::Off);
  CHECK(driver.logic.sensor_silence_episodes() == 0);  // landed is not airborne
  // Waiting and landed fly the formation's set-point unchanged (the law does not run).
  KinematicState formation_reference;
  formation_reference.position = Vector3(4.0, 5.0, 6.0);
  const VehicleModeSetpoint setpoint = driver.logic.law_setpoint(formation_reference, Vector3(0.0, 1.0, 0.0), 99.0);
  CHECK(setpoint.follows_formation && setpoint.reference.position == formation_reference.position);
  CHECK(setpoint.reference_acceleration == Vector3(0.0, 1.0, 0.0));
}

void formation_setpoint_is_the_formations() {
  ModeDriver driver = in_formation();
  KinematicState formation_reference;
  formation_reference.position = Vector3(1.0, 2.0, 3.0);
  formation_reference.velocity = Vector3(0.5, 0.0, 0.0);
  const VehicleModeSetpoint setpoint = driver.logic.law_setpoint(formation_reference, Vector3(0.0, 0.1, 0.0), 10.0);
  CHECK(setpoint.follows_formation);
  CHECK(setpoint.reference.position == formation_reference.position);
  CHECK(setpoint.reference.velocity == formation_reference.velocity);
  CHECK(setpoint.reference_acceleration == Vector3(0.0, 0.1, 0.0));
}

void non_finite_input_changes_nothing() {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double infinity = std::numeric_limits<double>::infinity();
  ModeDriver driver = in_formation();
  driver.ticks(kSilenceTicks - 1, false);
  const double now = driver.inputs.time;
  // Rejected ticks are not counted as silent ticks, and move no mode.
  CHECK(driver.tick(false, nan).input_rejected);
  driver.inputs.sensor_position = Vector3(0.0, infinity, 0.0);
  VehicleModeOutput output = driver.tick(false, now + kTick);
  CHECK(output.input_rejected && output.mode == VehicleMode::Formation && output.sensors_fresh);
  driver.inputs.sensor_position = Vector3(nan, 0.0, 2.0);
  driver.inputs.land_commanded = true;
  output = driver.tick(false, now + 2 * kTick);
  CHECK(output.input_rejected && output.mode == VehicleMode::Formation);
  CHECK(driver.logic.rejected_input_count() == 3);
  driver.inputs.land_commanded = false;
  driver.inputs.sensor_position = Vector3(0.0, 0.0, 2.0);
  output = driver.tick(false, now + 3 * kTick);
  CHECK(!output.input_rejected && output.mode == VehicleMode::FailsafeHold);
  // A set-point asked for at a time that is not finite stays finite.
  driver.tick(false, now + 2.5);
  CHECK(driver.logic.mode() == VehicleMode::FailsafeDescend);
  for (const double time : {nan, infinity, -infinity}) {
    const VehicleModeSetpoint setpoint = driver.logic.law_setpoint(KinematicState(), Vector3::Zero(), time);
    CHECK(is_finite(setpoint.reference) && setpoint.reference_acceleration.allFinite());
  }
}

void parameters_are_validated_once() {
  const auto rejected = [](const VehicleModeParameters& parameters, double rate_loop_hz) {
    try {
      VehicleModeLogic logic(parameters, rate_loop_hz, kBraking);
    } catch (const std::invalid_argument&) {
      return true;
    }
    return false;
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CHECK(!rejected(VehicleModeParameters(), kRateLoopHz));
  CHECK(rejected(VehicleModeParameters(), 0.0));
  CHECK(rejected(VehicleModeParameters(), nan));
  VehicleModeParameters parameters;
  parameters.sensor_timeout = 0.0;
  CHECK(rejected(parameters, kRateLoopHz));
  parameters = VehicleModeParameters();
  parameters.failsafe_hold_time = -0.1;
  CHECK(rejected(parameters, kRateLoopHz));
  parameters = VehicleModeParameters();
  parameters.failsafe_recovery_time = nan;
  CHECK(rejected(parameters, kRateLoopHz));
  parameters = VehicleModeParameters();
  parameters.descent_speed = 0.0;
  CHECK(rejected(parameters, kRateLoopHz));
  parameters = VehicleModeParameters();
  parameters.landed_height = std::numeric_limits<double>::infinity();
  CHECK(rejected(parameters, kRateLoopHz));
  parameters = VehicleModeParameters();
  parameters.descent_floor_height = nan;
  CHECK(rejected(parameters, kRateLoopHz));
  parameters = VehicleModeParameters();
  parameters.landed_vertical_speed = 0.0;
  CHECK(rejected(parameters, kRateLoopHz));
  for (const double fraction : {0.0, 1.0, nan}) {
    parameters = VehicleModeParameters();
    parameters.landed_thrust_fraction = fraction;
    CHECK(rejected(parameters, kRateLoopHz));
  }
  parameters = VehicleModeParameters();
  parameters.landed_time = -0.01;
  CHECK(rejected(parameters, kRateLoopHz));
  // The timeout in ticks: rounded up, at least one.
  CHECK(VehicleModeLogic(VehicleModeParameters(), kRateLoopHz, kBraking).sensor_silence_ticks() == kSilenceTicks);
  parameters = VehicleModeParameters();
  parameters.sensor_timeout = 0.001;
  CHECK(VehicleModeLogic(parameters, kRateLoopHz, kBraking).sensor_silence_ticks() == 1);
  parameters.sensor_timeout = 0.0041;
  CHECK(VehicleModeLogic(parameters, kRateLoopHz, kBraking).sensor_silence_ticks() == 2);
  // The braking deceleration a hold is placed by: positive and finite.
  for (const double braking : {0.0, -1.0, nan}) {
    try {
      VehicleModeLogic logic(VehicleModeParameters(), kRateLoopHz, braking);
      CHECK(false);
    } catch (const std::invalid_argument& error) {
      CHECK(std::string(error.what()).find("braking_deceleration") != std::string::npos);
    }
  }
  // A rejected set leaves the last good one in place.
  VehicleModeLogic logic(VehicleModeParameters(), kRateLoopHz, kBraking);
  parameters = VehicleModeParameters();
  parameters.sensor_timeout = 0.012;
  logic.set_parameters(parameters, kRateLoopHz);
  parameters.descent_speed = -1.0;
  try {
    logic.set_parameters(parameters, kRateLoopHz);
    CHECK(false);
  } catch (const std::invalid_argument& error) {
    CHECK(std::string(error.what()).find("descent_speed") != std::string::npos);
  }
  CHECK(logic.sensor_silence_ticks() == 3 && logic.parameters().descent_speed == 0.5);
  // The shorter timeout acts: three silent ticks are silence.
  ModeDriver driver;
  driver.logic.set_parameters(logic.parameters(), kRateLoopHz);
  driver.inputs.plant_flying = true;
  driver.tick(true, 0.0);
  CHECK(driver.ticks(2, false).mode == VehicleMode::Formation);
  CHECK(driver.ticks(1, false).mode == VehicleMode::FailsafeHold);
}

void mode_names() {
  CHECK(std::string(vehicle_mode_name(VehicleMode::Waiting)) == "waiting");
  CHECK(std::string(vehicle_mode_name(VehicleMode::Formation)) == "formation");
  CHECK(std::string(vehicle_mode_name(VehicleMode::FailsafeHold)) == "failsafe-hold");
  CHECK(std::string(vehicle_mode_name(VehicleMode::FailsafeDescend)) == "failsafe-descend");
  CHECK(std::string(vehicle_mode_name(VehicleMode::Landing)) == "landing");
  CHECK(std::string(vehicle_mode_name(VehicleMode::Landed)) == "landed");
  CHECK(!is_airborne_mode(VehicleMode::Waiting) && !is_airborne_mode(VehicleMode::Landed));
  CHECK(is_airborne_mode(VehicleMode::Formation) && is_airborne_mode(VehicleMode::FailsafeHold) &&
        is_airborne_mode(VehicleMode::FailsafeDescend) && is_airborne_mode(VehicleMode::Landing));
}

// Through every mode, a recovery included, with update() and law_setpoint() counted.
void update_does_not_allocate() {
  VehicleModeLogic logic(VehicleModeParameters(), kRateLoopHz, kBraking);
  VehicleModeInputs inputs;
  inputs.sensor_position = Vector3(0.0, 0.0, 2.0);
  inputs.collective_thrust_fraction = 0.8;  // low: on the ground once low enough for long enough
  double checksum = 0.0;
  int modes_seen = 0;
  const long long before = pigeon_test::allocation_count();
  for (int tick = 0; tick < 4000; ++tick) {
    inputs.plant_flying = tick >= 10;
    const bool silent = (tick >= 500 && tick < 600) || (tick >= 800 && tick < 1500);
    if (!silent) ++inputs.sensor_sequence;
    if (logic.mode() == VehicleMode::FailsafeDescend) inputs.sensor_position.z() -= 0.002;
    inputs.time = tick == 700 ? std::numeric_limits<double>::quiet_NaN() : tick * kTick;
    const VehicleModeOutput output = logic.update(inputs);
    modes_seen |= 1 << static_cast<int>(output.mode);
    checksum += logic.law_setpoint(KinematicState(), Vector3::Zero(), tick * kTick).reference.position.z();
  }
  const long long allocations = pigeon_test::allocation_count() - before;
  std::printf("allocations in 4000 mode-logic ticks: %lld (checksum %.3f)\n", allocations, checksum);
  CHECK(allocations == 0);
  // Waiting, formation, hold, descent and landed were all passed through, with one recovery.
  CHECK(modes_seen == (1 << 0 | 1 << 1 | 1 << 2 | 1 << 3 | 1 << 5));
  CHECK(logic.failsafe_recoveries() == 1 && logic.rejected_input_count() == 1);
}

// PX4's data-link-loss failsafe: armed once the station was heard, silent for longer than the
// timeout in formation: hold where it is (sensors fresh: closed loop), then land; heard again
// during the hold: back to formation.
}  // namespace

int main() {
  waiting_to_formation();
  land_command_while_waiting_waits_for_the_flight();
  formation_stays_while_samples_come();
  formation_to_failsafe_hold_on_silence();
  formation_to_landing_on_command();
  failsafe_hold_to_descent_after_the_hold_time();
  failsafe_hold_recovers_after_fresh_samples();
  failsafe_hold_timer_survives_short_returns();
  failsafe_hold_to_landing_on_command();
  failsafe_descent_is_latched();
  descent_ends_landed_once_low_still_and_at_low_thrust_for_the_landed_time();
  landed_stays_landed();
  formation_setpoint_is_the_formations();
  non_finite_input_changes_nothing();
  parameters_are_validated_once();
  mode_names();
  update_does_not_allocate();
  return pigeon_test::test_exit_code();
}
