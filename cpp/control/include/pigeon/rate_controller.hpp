// Inner body-rate loop (250 Hz), after PX4's RateControl: PID on the rate error with the
// derivative on the measurement, integrator frozen in the direction the mixer reports saturated.
#pragma once

#include "pigeon/math_types.hpp"
#include "pigeon/motor_mixer.hpp"

namespace pigeon {

struct RateControllerParameters {
  Vector3 proportional = Vector3(0.40, 0.40, 0.20);   // N m / (rad/s)
  Vector3 integral = Vector3(0.20, 0.20, 0.10);       // N m / rad
  Vector3 derivative = Vector3(0.002, 0.002, 0.0);    // N m / (rad/s^2)
  Vector3 integrator_limit = Vector3(0.3, 0.3, 0.3);  // N m
};

class RateController {
 public:
  explicit RateController(const RateControllerParameters& parameters = RateControllerParameters());
  void set_parameters(const RateControllerParameters& parameters);
  void reset();
  void set_saturation_status(const MixerOutput& mixer_output) noexcept;
  // Returns the body torque (N m). Non-finite input returns the last valid torque.
  Vector3 update(const Vector3& rate_setpoint, const Vector3& body_rates, double dt) noexcept;

 private:
  RateControllerParameters parameters_;
  Vector3 integrator_ = Vector3::Zero();
  Vector3 previous_rates_ = Vector3::Zero();
  Vector3 last_torque_ = Vector3::Zero();
  bool saturated_positive_[3] = {false, false, false};
  bool saturated_negative_[3] = {false, false, false};
};

}  // namespace pigeon
