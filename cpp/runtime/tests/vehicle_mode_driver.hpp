// The mode logic of one vehicle driven tick by tick with plain values, for the tests of its state
// machine (test_vehicle_mode_logic.cpp, test_vehicle_mode_link_loss.cpp).
#pragma once

#include <cstdint>

#include "pigeon/vehicle_mode_logic.hpp"
#include "test_support.hpp"

namespace pigeon_test {

using pigeon::Vector3;
using pigeon::VehicleMode;
using pigeon::VehicleModeInputs;
using pigeon::VehicleModeLogic;
using pigeon::VehicleModeOutput;
using pigeon::VehicleModeParameters;

constexpr double kRateLoopHz = 250.0;
constexpr int kSilenceTicks = 25;            // the default timeout, 0.1 s, at 250 Hz
constexpr double kTick = 1.0 / kRateLoopHz;  // s
constexpr double kBraking = 2.5;             // m/s^2, the filter's defaults: braking_share 0.5 of a_max 5

// Feeds one VehicleModeLogic tick by tick; a tick either brings a new sample or repeats the last.
struct ModeDriver {
  VehicleModeLogic logic{VehicleModeParameters(), kRateLoopHz, kBraking};
  VehicleModeInputs inputs;
  VehicleModeOutput last;
  std::int64_t next_sequence = 0;

  VehicleModeOutput tick(bool new_sample, double time) {
    if (new_sample) inputs.sensor_sequence = next_sequence++;
    inputs.time = time;
    last = logic.update(inputs);
    return last;
  }
  // `count` ticks from inputs.time on, one kTick apart; returns the last output.
  VehicleModeOutput ticks(int count, bool new_samples) {
    for (int k = 0; k < count; ++k) tick(new_samples, inputs.time + kTick);
    return last;
  }
};

// A vehicle in formation at 2 m, its last tick at t = 10 s with a new sample.
inline ModeDriver in_formation() {
  ModeDriver driver;
  driver.inputs.sensor_position = Vector3(1.0, -2.0, 2.0);
  driver.inputs.plant_flying = true;
  driver.tick(true, 10.0);
  CHECK(driver.logic.mode() == VehicleMode::Formation);
  return driver;
}

// Silent from the tick after t = 10 s until the failsafe hold begins, at the 25th silent tick.
inline ModeDriver in_failsafe_hold() {
  ModeDriver driver = in_formation();
  driver.ticks(kSilenceTicks, false);
  CHECK(driver.logic.mode() == VehicleMode::FailsafeHold);
  return driver;
}

}  // namespace pigeon_test
