// X-configuration mixer: collective thrust and body torques to per-motor thrusts, with saturation
// that keeps roll and pitch authority first, then yaw, then collective.
// Body frame x forward, y left, z up; arms at 45 degrees. Motor order (as PX4's quad X):
//   0 front-right (CCW seen from above), 1 rear-left (CCW), 2 front-left (CW), 3 rear-right (CW).
// A CCW rotor's drag turns the body clockwise: yaw torque -k_m w^2 for motors 0, 1, +k_m w^2 for 2, 3.
#pragma once

#include "pigeon/math_types.hpp"
#include "pigeon/quadrotor_parameters.hpp"

namespace pigeon {

struct MixerOutput {
  Vector4 motor_thrusts = Vector4::Zero();  // N, within [min, max] motor thrust
  bool saturated = false;
  // Per axis (roll, pitch, yaw): the demanded torque could not be met in the positive / negative sense.
  bool saturated_positive[3] = {false, false, false};
  bool saturated_negative[3] = {false, false, false};
};

class MotorMixer {
 public:
  explicit MotorMixer(const QuadrotorParameters& parameters = QuadrotorParameters());
  MixerOutput mix(double collective_thrust, const Vector3& body_torque) const noexcept;
  // Total thrust and body torque produced by four motor thrusts (the inverse map).
  void forces(const Vector4& motor_thrusts, double* collective_thrust, Vector3* body_torque) const noexcept;

 private:
  QuadrotorParameters parameters_;
};

}  // namespace pigeon
