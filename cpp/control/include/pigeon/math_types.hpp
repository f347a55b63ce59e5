// Fixed-size math types shared by every part of the core. Inertial frame: x east, y north, z up.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

namespace pigeon {

using Vector2 = Eigen::Vector2d;
using Vector3 = Eigen::Vector3d;
using Vector4 = Eigen::Vector4d;
using Matrix3 = Eigen::Matrix3d;
using Quaternion = Eigen::Quaterniond;

constexpr double kGravity = 9.81;  // m/s^2
constexpr double kPi = 3.14159265358979323846;

struct KinematicState {
  Vector3 position = Vector3::Zero();  // m
  Vector3 velocity = Vector3::Zero();  // m/s
};

// An angle (rad) into [-pi, pi]: std::remainder(angle, 2 pi), which is the angle itself whenever
// |angle| <= pi (the quotient is then within 1/2 and rounds to 0), so only those beyond pay for it.
inline double wrapped_angle(double angle) noexcept {
  return std::fabs(angle) <= kPi ? angle : std::remainder(angle, 2.0 * kPi);
}

inline bool is_finite(const KinematicState& state) { return state.position.allFinite() && state.velocity.allFinite(); }

}  // namespace pigeon
