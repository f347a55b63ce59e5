// Physical parameters of one quadrotor. Defaults describe the paper's vehicle: 1.45 kg, 350 mm
// wheelbase, X configuration.
#pragma once

#include <string>

#include "pigeon/math_types.hpp"

namespace pigeon {

struct QuadrotorParameters {
  double mass = 1.45;                                 // kg
  double wheelbase = 0.35;                            // m, motor-to-motor across the diagonal
  Vector3 inertia = Vector3(0.0142, 0.0142, 0.0260);  // kg m^2, diagonal of J
  double thrust_coefficient = 8.5e-6;                 // N / (rad/s)^2, thrust = k_f w^2
  double drag_torque_coefficient = 1.36e-7;           // N m / (rad/s)^2, yaw torque = k_m w^2
  double motor_time_constant = 0.03;                  // s, first-order lag of motor speed
  double min_motor_speed = 0.0;                       // rad/s
  double max_motor_speed = 1000.0;                    // rad/s (8.5 N per motor, thrust/weight 2.4)
  Vector3 linear_drag = Vector3(0.15, 0.15, 0.25);    // N / (m/s), on air-relative velocity
  double body_radius = 0.25;                          // m, used for collision metrics

  double max_motor_thrust() const { return thrust_coefficient * max_motor_speed * max_motor_speed; }
  double arm_length() const { return 0.5 * wheelbase; }
};

std::string validate(const QuadrotorParameters& parameters);

}  // namespace pigeon
