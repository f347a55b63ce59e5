// Validation of the physical parameters of a quadrotor: one message naming the first bad field,
// its value and what was expected; an empty string when the parameters describe a flyable vehicle.
#include "pigeon/quadrotor_parameters.hpp"

#include <cmath>
#include <sstream>

namespace pigeon {
namespace {

std::string format_value(double value) {
  std::ostringstream stream;
  stream << value;
  return stream.str();
}

std::string format_value(const Vector3& value) {
  std::ostringstream stream;
  stream << "[" << value.x() << ", " << value.y() << ", " << value.z() << "]";
  return stream.str();
}

template <typename Value>
std::string complaint(const char* field, const Value& value, const std::string& expectation) {
  return std::string(field) + ": " + format_value(value) + ": expected " + expectation;
}

bool is_positive(double value) { return std::isfinite(value) && value > 0.0; }
bool is_positive(const Vector3& value) { return value.allFinite() && (value.array() > 0.0).all(); }
bool is_non_negative(const Vector3& value) { return value.allFinite() && (value.array() >= 0.0).all(); }

}  // namespace

std::string validate(const QuadrotorParameters& parameters) {
  const QuadrotorParameters& p = parameters;
  if (!is_positive(p.mass)) return complaint("mass", p.mass, "a positive number of kilograms");
  if (!is_positive(p.wheelbase)) return complaint("wheelbase", p.wheelbase, "a positive number of metres");
  if (!is_positive(p.inertia)) {
    return complaint("inertia", p.inertia, "three positive numbers (kg m^2, diagonal of J)");
  }
  if (!is_positive(p.thrust_coefficient)) {
    return complaint("thrust_coefficient", p.thrust_coefficient, "a positive number of N / (rad/s)^2");
  }
  if (!is_positive(p.drag_torque_coefficient)) {
    return complaint("drag_torque_coefficient", p.drag_torque_coefficient, "a positive number of N m / (rad/s)^2");
  }
  if (!is_positive(p.motor_time_constant)) {
    return complaint("motor_time_constant", p.motor_time_constant, "a positive number of seconds");
  }
  if (!(std::isfinite(p.min_motor_speed) && p.min_motor_speed >= 0.0)) {
    return complaint("min_motor_speed", p.min_motor_speed, "a non-negative number of rad/s");
  }
  if (!(std::isfinite(p.max_motor_speed) && p.max_motor_speed > p.min_motor_speed)) {
    return complaint("max_motor_speed", p.max_motor_speed,
                     "a finite number of rad/s above min_motor_speed (" + format_value(p.min_motor_speed) + ")");
  }
  if (!is_non_negative(p.linear_drag)) {
    return complaint("linear_drag", p.linear_drag, "three non-negative numbers (N / (m/s))");
  }
  if (!is_positive(p.body_radius)) return complaint("body_radius", p.body_radius, "a positive number of metres");

  const double weight = p.mass * kGravity;
  if (!(4.0 * p.max_motor_thrust() > weight)) {
    const double speed_needed = std::sqrt(weight / (4.0 * p.thrust_coefficient));
    return complaint("max_motor_speed", p.max_motor_speed,
                     "enough for four motors to lift " + format_value(p.mass) + " kg (more than " +
                         format_value(speed_needed) + " rad/s)");
  }
  const double min_motor_thrust = p.thrust_coefficient * p.min_motor_speed * p.min_motor_speed;
  if (!(4.0 * min_motor_thrust < weight)) {
    const double speed_allowed = std::sqrt(weight / (4.0 * p.thrust_coefficient));
    return complaint("min_motor_speed", p.min_motor_speed,
                     "low enough for the vehicle to hover (less than " + format_value(speed_allowed) + " rad/s)");
  }
  return std::string();
}

}  // namespace pigeon
