// One sensor sample as the onboard cascade reads it: estimated position/velocity, attitude and
// body rates. The sensor model (sim) produces it; the cascade (control) consumes it.
#pragma once

#include "pigeon/math_types.hpp"

namespace pigeon {

struct SensorSample {
  KinematicState kinematics;                 // m, m/s
  Vector3 roll_pitch_yaw = Vector3::Zero();  // rad
  Vector3 body_rates = Vector3::Zero();      // rad/s
};

}  // namespace pigeon
