// Paper eq. (11). With R of eq. (2) (ZYX), R e3 = [c_phi s_theta c_psi + s_phi s_psi,
// c_phi s_theta s_psi - s_phi c_psi, c_phi c_theta]; solving (T/m) R e3 = U + g e3 for phi and
// theta gives eq. (11). (The printed R13 carries a stray S_theta; the standard ZYX entry is used.)
// The command is limited before solving: vertical demand at least 0.3 g upward, then the horizontal
// part scaled so that the thrust vector leans at most max_tilt from vertical, which bounds both
// roll and pitch by max_tilt. The vertical part, and so the altitude, has priority over the
// horizontal one.
#include "pigeon/attitude_command.hpp"

#include <algorithm>
#include <cmath>

namespace pigeon {
namespace {

// Far beyond any vehicle (1000 g); keeps m ||U + g e3|| finite for any finite input.
constexpr double kLargestAcceleration = 1.0e4;       // m/s^2
constexpr double kLargestTilt = 0.5 * kPi - 1.0e-3;  // rad

double bounded(double value) {
  if (!std::isfinite(value)) return 0.0;
  return std::min(kLargestAcceleration, std::max(-kLargestAcceleration, value));
}

}  // namespace

AttitudeSetpoint attitude_from_acceleration(const Vector3& acceleration, double yaw, double mass,
                                            double max_tilt) noexcept {
  const double held_yaw = std::isfinite(yaw) ? yaw : 0.0;
  const double tilt_limit = std::isfinite(max_tilt) ? std::min(kLargestTilt, std::max(0.0, max_tilt)) : 0.0;
  const double cosine_yaw = std::cos(held_yaw);
  const double sine_yaw = std::sin(held_yaw);

  const double ux = bounded(acceleration.x());
  const double uy = bounded(acceleration.y());
  const double vertical = std::max(bounded(acceleration.z()) + kGravity, 0.3 * kGravity);
  // The numerators of eq. (11): along the heading (pitch) and across it (roll).
  double forward = ux * cosine_yaw + uy * sine_yaw;
  double across = ux * sine_yaw - uy * cosine_yaw;

  const double horizontal = std::hypot(forward, across);
  const double largest_horizontal = vertical * std::tan(tilt_limit);
  if (horizontal > largest_horizontal) {
    const double scale = largest_horizontal / horizontal;
    forward *= scale;
    across *= scale;
  }

  const double magnitude = std::sqrt(forward * forward + across * across + vertical * vertical);
  AttitudeSetpoint setpoint;
  setpoint.roll_pitch_yaw =
      Vector3(std::asin(std::min(1.0, std::max(-1.0, across / magnitude))), std::atan2(forward, vertical), held_yaw);
  setpoint.collective_thrust = mass * magnitude;
  return setpoint;
}

}  // namespace pigeon
