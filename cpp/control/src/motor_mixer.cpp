// X-configuration motor mixer with prioritised desaturation: roll and pitch are kept first (scaled
// down together, keeping their direction, only if they alone exceed the motors' range), then yaw is
// reduced to what still fits, and the collective thrust is moved last to bring every motor in range.
#include "pigeon/motor_mixer.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace pigeon {
namespace {

// Signs of each motor's contribution (order and spin as in motor_mixer.hpp).
constexpr double kRollSign[4] = {-1.0, 1.0, 1.0, -1.0};
constexpr double kPitchSign[4] = {-1.0, 1.0, -1.0, 1.0};
constexpr double kYawSign[4] = {-1.0, -1.0, 1.0, 1.0};

double finite_or_zero(double value) { return std::isfinite(value) ? value : 0.0; }

}  // namespace

MotorMixer::MotorMixer(const QuadrotorParameters& parameters) : parameters_(parameters) {
  const std::string problem = validate(parameters);
  if (!problem.empty()) throw std::invalid_argument(problem);
}

MixerOutput MotorMixer::mix(double collective_thrust, const Vector3& body_torque) const noexcept {
  MixerOutput output;
  const double thrust_coefficient = parameters_.thrust_coefficient;
  const double min_thrust = thrust_coefficient * parameters_.min_motor_speed * parameters_.min_motor_speed;
  const double max_thrust = parameters_.max_motor_thrust();
  const double thrust_range = max_thrust - min_thrust;
  const double arm_offset = parameters_.arm_length() * std::sqrt(0.5);
  const double yaw_moment_arm = parameters_.drag_torque_coefficient / thrust_coefficient;

  const bool input_finite = std::isfinite(collective_thrust) && body_torque.allFinite();
  const double thrust = finite_or_zero(collective_thrust);
  const Vector3 torque(finite_or_zero(body_torque.x()), finite_or_zero(body_torque.y()),
                       finite_or_zero(body_torque.z()));

  // Per-motor thrust offsets of the exact inverse of forces().
  const double roll_share = 0.25 * torque.x() / arm_offset;
  const double pitch_share = 0.25 * torque.y() / arm_offset;
  const double yaw_share = 0.25 * torque.z() / yaw_moment_arm;
  double roll_pitch[4];
  double yaw[4];
  for (int motor = 0; motor < 4; ++motor) {
    roll_pitch[motor] = kRollSign[motor] * roll_share + kPitchSign[motor] * pitch_share;
    yaw[motor] = kYawSign[motor] * yaw_share;
  }

  // 1. Roll and pitch alone must fit in the motors' range.
  const double roll_pitch_span =
      *std::max_element(roll_pitch, roll_pitch + 4) - *std::min_element(roll_pitch, roll_pitch + 4);
  if (roll_pitch_span > thrust_range) {
    const double scale = thrust_range / roll_pitch_span;
    for (double& share : roll_pitch) share *= scale;
    for (int axis = 0; axis < 2; ++axis) {
      output.saturated_positive[axis] = torque[axis] > 0.0;
      output.saturated_negative[axis] = torque[axis] < 0.0;
    }
    output.saturated = true;
  }

  // 2. The largest fraction of yaw for which the spread between any two motors stays in range.
  double yaw_fraction = 1.0;
  for (int high = 0; high < 4; ++high) {
    for (int low = 0; low < 4; ++low) {
      const double yaw_difference = yaw[high] - yaw[low];
      if (yaw_difference <= 0.0) continue;
      const double room = thrust_range - (roll_pitch[high] - roll_pitch[low]);
      yaw_fraction = std::min(yaw_fraction, std::max(0.0, room / yaw_difference));
    }
  }
  if (yaw_fraction < 1.0) {
    output.saturated_positive[2] = torque.z() > 0.0;
    output.saturated_negative[2] = torque.z() < 0.0;
    output.saturated = true;
  }

  // 3. The collective moves to bring every motor within [min, max].
  double differential[4];
  for (int motor = 0; motor < 4; ++motor) differential[motor] = roll_pitch[motor] + yaw_fraction * yaw[motor];
  const double lowest_base = min_thrust - *std::min_element(differential, differential + 4);
  const double highest_base = max_thrust - *std::max_element(differential, differential + 4);
  double base = 0.25 * thrust;
  if (base > highest_base) {
    base = highest_base;
    output.saturated = true;
  }
  if (base < lowest_base) {
    base = lowest_base;
    output.saturated = true;
  }
  for (int motor = 0; motor < 4; ++motor) {
    output.motor_thrusts[motor] = std::min(max_thrust, std::max(min_thrust, base + differential[motor]));
  }
  if (!input_finite) output.saturated = true;
  return output;
}

void MotorMixer::forces(const Vector4& motor_thrusts, double* collective_thrust, Vector3* body_torque) const noexcept {
  const double arm_offset = parameters_.arm_length() * std::sqrt(0.5);
  const double yaw_moment_arm = parameters_.drag_torque_coefficient / parameters_.thrust_coefficient;
  double thrust = 0.0;
  Vector3 torque = Vector3::Zero();
  for (int motor = 0; motor < 4; ++motor) {
    thrust += motor_thrusts[motor];
    torque.x() += kRollSign[motor] * arm_offset * motor_thrusts[motor];
    torque.y() += kPitchSign[motor] * arm_offset * motor_thrusts[motor];
    torque.z() += kYawSign[motor] * yaw_moment_arm * motor_thrusts[motor];
  }
  if (collective_thrust != nullptr) *collective_thrust = thrust;
  if (body_torque != nullptr) *body_torque = torque;
}

}  // namespace pigeon
