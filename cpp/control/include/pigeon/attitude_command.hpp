// Paper eq. (11): desired roll and pitch from the acceleration command U, yaw held, and the
// collective thrust m ||U + g e3||.
#pragma once

#include "pigeon/math_types.hpp"

namespace pigeon {

struct AttitudeSetpoint {
  Vector3 roll_pitch_yaw = Vector3::Zero();  // rad
  double collective_thrust = 0.0;            // N
};

// max_tilt bounds roll and pitch; the vertical demand is kept at least 0.3 g upward.
AttitudeSetpoint attitude_from_acceleration(const Vector3& acceleration, double yaw, double mass,
                                            double max_tilt) noexcept;

}  // namespace pigeon
