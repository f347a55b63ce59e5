// The vehicle's link-loss failsafe, driven tick by tick with plain values: the ground station
// silent (hold at the point where braking stops the vehicle, then land; heard again: formation),
// with the sensors silent too (the sensor failsafe), and the blind descent that disarms after its
// time bound.
#include <cmath>
#include <limits>

#include "pigeon/vehicle_mode_logic.hpp"
#include "test_support.hpp"
#include "vehicle_mode_driver.hpp"

using namespace pigeon;
using namespace pigeon_test;

namespace {

void station_silence_holds_then_lands() {
  ModeDriver driver = in_formation();
  driver.inputs.station_silence = -1.0;  // never heard: no failsafe however long
  CHECK(driver.ticks(2000, true).mode == VehicleMode::Formation);
  driver.inputs.station_silence = 5.0;  // the timeout (5 s) itself is not yet silence
  CHECK(driver.ticks(1, true).mode == VehicleMode::Formation);
  driver.inputs.station_silence = 5.01;
  VehicleModeOutput output = driver.ticks(1, true);
  const double hold_start = driver.inputs.time;
  CHECK(output.mode == VehicleMode::FailsafeHold && output.motors == VehicleMotorDemand::ClosedLoop);
  CHECK(driver.logic.station_silence_episodes() == 1 && driver.logic.sensor_silence_episodes() == 0);
  VehicleModeSetpoint setpoint = driver.logic.law_setpoint(KinematicState(), Vector3::Zero(), hold_start + 1.0);
  CHECK(!setpoint.follows_formation && (setpoint.reference.position - Vector3(1.0, -2.0, 2.0)).norm() < 1e-12);
  // Heard again within the hold: formation (the fresh samples alone would not end it).
  driver.inputs.station_silence = 0.2;
  CHECK(driver.ticks(1, true).mode == VehicleMode::Formation);
  // Silent again, for longer than the hold (3 s): the descent, latched even if the station returns.
  driver.inputs.station_silence = 6.0;
  driver.ticks(1, true);
  const double second_hold = driver.inputs.time;
  CHECK(driver.logic.mode() == VehicleMode::FailsafeHold && driver.logic.station_silence_episodes() == 2);
  driver.tick(true, second_hold + 2.99);
  CHECK(driver.logic.mode() == VehicleMode::FailsafeHold);
  output = driver.tick(true, second_hold + 3.0);
  CHECK(output.mode == VehicleMode::FailsafeDescend && output.motors == VehicleMotorDemand::ClosedLoop);
  driver.inputs.station_silence = 0.0;
  CHECK(driver.ticks(10, true).mode == VehicleMode::FailsafeDescend);
  // Off (timeout 0): silence changes nothing.
  VehicleModeParameters off;
  off.station_timeout = 0.0;
  ModeDriver quiet = in_formation();
  quiet.logic.set_parameters(off, kRateLoopHz);
  quiet.inputs.station_silence = 1e6;
  CHECK(quiet.ticks(10, true).mode == VehicleMode::Formation);
}

// A vehicle at speed holds where braking stops it, not where the hold began (it would overshoot that
// point and fly back against whoever follows it): 2 m/s along x at 2.5 m/s^2 stops 0.8 m on. It
// holds that point still (no velocity in the set-point) and descends from it after its hold time.
void a_hold_at_speed_holds_where_braking_stops_it() {
  ModeDriver driver = in_formation();
  driver.inputs.sensor_velocity = Vector3(2.0, 0.0, -0.2);
  driver.inputs.station_silence = 6.0;
  const VehicleModeOutput output = driver.ticks(1, true);
  const double hold_start = driver.inputs.time;
  CHECK(output.mode == VehicleMode::FailsafeHold && output.motors == VehicleMotorDemand::ClosedLoop);
  driver.inputs.sensor_position = Vector3(1.7, -2.0, 2.0);  // braking: the hold point stays
  driver.inputs.sensor_velocity = Vector3(0.5, 0.0, 0.0);
  driver.tick(true, hold_start + 1.0);
  VehicleModeSetpoint setpoint = driver.logic.law_setpoint(KinematicState(), Vector3::Zero(), hold_start + 1.0);
  CHECK((setpoint.reference.position - Vector3(1.8, -2.0, 2.0)).norm() < 1e-12);
  CHECK(setpoint.reference.velocity.norm() == 0.0 && setpoint.reference_acceleration.norm() == 0.0);
  CHECK(driver.tick(true, hold_start + 3.0).mode == VehicleMode::FailsafeDescend);
  setpoint = driver.logic.law_setpoint(KinematicState(), Vector3::Zero(), hold_start + 4.0);
  CHECK((setpoint.reference.position - Vector3(1.8, -2.0, 1.5)).norm() < 1e-12);
  // At rest, or with a velocity that is not finite, the hold is where it began.
  for (const double speed : {0.0, std::numeric_limits<double>::quiet_NaN()}) {
    ModeDriver still = in_formation();
    still.inputs.sensor_velocity = Vector3(speed, 0.0, 0.0);
    still.ticks(kSilenceTicks, false);
    CHECK(still.logic.mode() == VehicleMode::FailsafeHold);
    const VehicleModeSetpoint hold = still.logic.law_setpoint(KinematicState(), Vector3::Zero(), 11.0);
    CHECK((hold.reference.position - Vector3(1.0, -2.0, 2.0)).norm() < 1e-12);
  }
}

// A station hold whose sensors then go silent becomes the sensors' failsafe (blind, timed by its own hold).
void station_hold_with_silent_sensors_is_the_sensor_failsafe() {
  ModeDriver driver = in_formation();
  driver.inputs.station_silence = 10.0;
  driver.ticks(1, true);
  CHECK(driver.logic.mode() == VehicleMode::FailsafeHold);
  const VehicleModeOutput output = driver.ticks(kSilenceTicks, false);
  CHECK(output.mode == VehicleMode::FailsafeHold && output.motors == VehicleMotorDemand::BlindHover);
  driver.inputs.station_silence = 0.0;  // the station back does not end a blind hold
  CHECK(driver.ticks(1, false).mode == VehicleMode::FailsafeHold);
}

// Blind, the vehicle cannot see the ground: its motors go off once it must be there, from the
// descent's start height at the descent speed plus the equal-thrust descent's time constant and
// the margin; not before. Samples that come back end it as usual.
void blind_descent_disarms_after_its_time_bound() {
  VehicleModeParameters parameters;
  parameters.blind_descent_time_constant = 5.8;  // 1.45 kg / 0.25 N s/m
  ModeDriver driver = in_failsafe_hold();
  driver.logic.set_parameters(parameters, kRateLoopHz);
  const double hold_start = driver.inputs.time;
  driver.tick(false, hold_start + 2.0);
  CHECK(driver.logic.mode() == VehicleMode::FailsafeDescend);
  // From 2 m at 0.5 m/s: (2 - 0.1) / 0.5 = 3.8 s, + 5.8 s + 2 s margin = 11.6 s after the descent began.
  const double bound = hold_start + 2.0 + 3.8 + 5.8 + 2.0;
  VehicleModeOutput output = driver.tick(false, bound - 0.01);
  CHECK(output.mode == VehicleMode::FailsafeDescend && output.motors == VehicleMotorDemand::BlindDescent);
  output = driver.tick(false, bound);
  CHECK(output.mode == VehicleMode::Landed && output.motors == VehicleMotorDemand::Off);
  CHECK(driver.logic.blind_disarmed());
  // Not when it can see: fresh samples above the landed height keep it descending.
  ModeDriver seeing = in_formation();
  seeing.logic.set_parameters(parameters, kRateLoopHz);
  seeing.inputs.land_commanded = true;
  seeing.ticks(1, true);
  CHECK(seeing.logic.mode() == VehicleMode::Landing);
  seeing.tick(true, seeing.inputs.time + 60.0);
  CHECK(seeing.logic.mode() == VehicleMode::Landing && !seeing.logic.blind_disarmed());
}

}  // namespace

int main() {
  station_silence_holds_then_lands();
  a_hold_at_speed_holds_where_braking_stops_it();
  station_hold_with_silent_sensors_is_the_sensor_failsafe();
  blind_descent_disarms_after_its_time_bound();
  return pigeon_test::test_exit_code();
}
