// RK4 integration of the quadrotor rigid body (paper eq. (1)-(3)) with lagged motors, body-frame
// linear drag on the air-relative velocity, and a ground plane at z = 0. The derivative uses no
// trigonometry: attitude is a quaternion and R is built from it algebraically.
#include "pigeon/quadrotor_plant.hpp"

#include <cmath>
#include <cstring>
#include <stdexcept>

namespace pigeon {
namespace {

// Flat integration state: position 0-2, velocity 3-5, quaternion (w, x, y, z) 6-9,
// body rates 10-12, motor speeds 13-16.
using FlatState = Eigen::Matrix<double, 17, 1>;

using StepConstants = QuadrotorPlant::StepConstants;

inline FlatState derivative(const FlatState& x, const StepConstants& c) {
  const double qw = x[6], qx = x[7], qy = x[8], qz = x[9];
  const double p = x[10], q = x[11], r = x[12];
  const double w0 = x[13] * x[13], w1 = x[14] * x[14], w2 = x[15] * x[15], w3 = x[16] * x[16];

  // Motor order and spin: 0 front-right CCW, 1 rear-left CCW, 2 front-left CW, 3 rear-right CW
  // (body x forward, y left, z up; a CCW rotor pushes the body clockwise seen from above).
  const double thrust = c.thrust_coefficient * (w0 + w1 + w2 + w3);
  const double torque_x = c.arm_thrust_coefficient * (-w0 + w1 + w2 - w3);
  const double torque_y = c.arm_thrust_coefficient * (-w0 + w1 - w2 + w3);
  const double torque_z = c.yaw_torque_coefficient * (-w0 - w1 + w2 + w3);

  // R (body to inertial) from the quaternion.
  const double xx = qx * qx, yy = qy * qy, zz = qz * qz;
  const double xy = qx * qy, xz = qx * qz, yz = qy * qz;
  const double wx = qw * qx, wy = qw * qy, wz = qw * qz;
  const double r00 = 1.0 - 2.0 * (yy + zz), r01 = 2.0 * (xy - wz), r02 = 2.0 * (xz + wy);
  const double r10 = 2.0 * (xy + wz), r11 = 1.0 - 2.0 * (xx + zz), r12 = 2.0 * (yz - wx);
  const double r20 = 2.0 * (xz - wy), r21 = 2.0 * (yz + wx), r22 = 1.0 - 2.0 * (xx + yy);

  // Drag on the air-relative velocity in body axes, plus thrust along body z, back to inertial.
  const double air_x = x[3] - c.wind_velocity.x(), air_y = x[4] - c.wind_velocity.y(),
               air_z = x[5] - c.wind_velocity.z();
  const double body_force_x = -c.linear_drag.x() * (r00 * air_x + r10 * air_y + r20 * air_z);
  const double body_force_y = -c.linear_drag.y() * (r01 * air_x + r11 * air_y + r21 * air_z);
  const double body_force_z = thrust - c.linear_drag.z() * (r02 * air_x + r12 * air_y + r22 * air_z);

  FlatState dx;
  dx.segment<3>(0) = x.segment<3>(3);
  dx[3] = (r00 * body_force_x + r01 * body_force_y + r02 * body_force_z) * c.inverse_mass;
  dx[4] = (r10 * body_force_x + r11 * body_force_y + r12 * body_force_z) * c.inverse_mass;
  dx[5] = (r20 * body_force_x + r21 * body_force_y + r22 * body_force_z) * c.inverse_mass - kGravity;

  dx[6] = -0.5 * (qx * p + qy * q + qz * r);
  dx[7] = 0.5 * (qw * p + qy * r - qz * q);
  dx[8] = 0.5 * (qw * q + qz * p - qx * r);
  dx[9] = 0.5 * (qw * r + qx * q - qy * p);

  // Euler's equations with the gyroscopic term -Omega x J Omega.
  const double jx = c.inertia.x(), jy = c.inertia.y(), jz = c.inertia.z();
  dx[10] = (torque_x - (jz - jy) * q * r) * c.inverse_inertia.x();
  dx[11] = (torque_y - (jx - jz) * r * p) * c.inverse_inertia.y();
  dx[12] = (torque_z - (jy - jx) * p * q) * c.inverse_inertia.z();

  dx.segment<4>(13) = (c.commanded_motor_speeds - x.segment<4>(13)) * c.inverse_motor_time_constant;
  return dx;
}

}  // namespace

Vector3 euler_angles_from_quaternion(const Quaternion& attitude) noexcept {
  const double w = attitude.w(), x = attitude.x(), y = attitude.y(), z = attitude.z();
  const double roll = std::atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y));
  const double sine_pitch = 2.0 * (w * y - z * x);
  const double pitch = std::asin(sine_pitch > 1.0 ? 1.0 : (sine_pitch < -1.0 ? -1.0 : sine_pitch));
  const double yaw = std::atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z));
  return Vector3(roll, pitch, yaw);
}

Quaternion quaternion_from_euler_angles(const Vector3& roll_pitch_yaw) noexcept {
  const double half_roll = 0.5 * roll_pitch_yaw.x();
  const double half_pitch = 0.5 * roll_pitch_yaw.y();
  const double half_yaw = 0.5 * roll_pitch_yaw.z();
  const double cr = std::cos(half_roll), sr = std::sin(half_roll);
  const double cp = std::cos(half_pitch), sp = std::sin(half_pitch);
  const double cy = std::cos(half_yaw), sy = std::sin(half_yaw);
  // q = q_z(yaw) * q_y(pitch) * q_x(roll), i.e. R = Rz Ry Rx as in eq. (2).
  return Quaternion(cy * cp * cr + sy * sp * sr, cy * cp * sr - sy * sp * cr, cy * sp * cr + sy * cp * sr,
                    sy * cp * cr - cy * sp * sr);
}

QuadrotorPlant::QuadrotorPlant(const QuadrotorParameters& parameters) : parameters_(parameters) {
  const std::string problem = validate(parameters);
  if (!problem.empty()) throw std::invalid_argument(problem);
  const QuadrotorParameters& p = parameters_;
  constants_.thrust_coefficient = p.thrust_coefficient;
  constants_.yaw_torque_coefficient = p.drag_torque_coefficient;
  // arm length / sqrt(2): the motor's x and y offsets in the X configuration
  constants_.arm_thrust_coefficient = p.thrust_coefficient * (p.arm_length() * std::sqrt(0.5));
  constants_.inverse_mass = 1.0 / p.mass;
  constants_.inertia = p.inertia;
  constants_.inverse_inertia = p.inertia.cwiseInverse();
  constants_.linear_drag = p.linear_drag;
  constants_.inverse_motor_time_constant = 1.0 / p.motor_time_constant;
  reset_to_hover(Vector3::Zero());
}

double QuadrotorPlant::hover_motor_speed() const {
  return std::sqrt(parameters_.mass * kGravity / (4.0 * parameters_.thrust_coefficient));
}

void QuadrotorPlant::reset_to_hover(const Vector3& position, double yaw) {
  state_ = QuadrotorState();
  state_.position = position;
  state_.attitude = quaternion_from_euler_angles(Vector3(0.0, 0.0, yaw));
  state_.motor_speeds = Vector4::Constant(hover_motor_speed());
}

// The same bits of command give the same speeds: compared bit for bit (so -0 and NaN are too).
void QuadrotorPlant::update_commanded_motor_speeds(const Vector4& motor_thrust_commands) noexcept {
  if (have_commanded_motor_speeds_ &&
      std::memcmp(motor_thrust_commands.data(), last_motor_thrust_commands_.data(), sizeof(double) * 4) == 0) {
    return;
  }
  const QuadrotorParameters& p = parameters_;
  for (int motor = 0; motor < 4; ++motor) {
    const double speed = std::sqrt(motor_thrust_commands[motor] / p.thrust_coefficient);
    // Written so that a NaN or negative command falls to the minimum speed.
    constants_.commanded_motor_speeds[motor] =
        speed > p.max_motor_speed ? p.max_motor_speed : (speed >= p.min_motor_speed ? speed : p.min_motor_speed);
  }
  last_motor_thrust_commands_ = motor_thrust_commands;
  have_commanded_motor_speeds_ = true;
}

void QuadrotorPlant::step(const Vector4& motor_thrust_commands, const Vector3& wind_velocity, double dt) noexcept {
  if (!(dt > 0.0) || !std::isfinite(dt)) return;
  update_commanded_motor_speeds(motor_thrust_commands);
  constants_.wind_velocity = wind_velocity.allFinite() ? wind_velocity : Vector3::Zero();
  const StepConstants& constants = constants_;

  FlatState x;
  x.segment<3>(0) = state_.position;
  x.segment<3>(3) = state_.velocity;
  x[6] = state_.attitude.w();
  x[7] = state_.attitude.x();
  x[8] = state_.attitude.y();
  x[9] = state_.attitude.z();
  x.segment<3>(10) = state_.body_rates;
  x.segment<4>(13) = state_.motor_speeds;

  const double half_dt = 0.5 * dt;
  const FlatState k1 = derivative(x, constants);
  const FlatState k2 = derivative(x + half_dt * k1, constants);
  const FlatState k3 = derivative(x + half_dt * k2, constants);
  const FlatState k4 = derivative(x + dt * k3, constants);
  x += (dt / 6.0) * (k1 + 2.0 * (k2 + k3) + k4);

  state_.position = x.segment<3>(0);
  state_.velocity = x.segment<3>(3);
  state_.attitude = Quaternion(x[6], x[7], x[8], x[9]).normalized();
  state_.body_rates = x.segment<3>(10);
  state_.motor_speeds = x.segment<4>(13);

  // The ground stops a vehicle that reaches it; friction takes the horizontal speed too.
  if (state_.position.z() < 0.0) {
    state_.position.z() = 0.0;
    state_.velocity.setZero();
  }
}

}  // namespace pigeon
