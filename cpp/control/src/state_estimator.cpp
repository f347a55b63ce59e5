// The linear Kalman filter of position and velocity (docs/control-law.md, "Onboard state estimate").
#include "pigeon/state_estimator.hpp"

#include <cmath>
#include <cstring>
#include <stdexcept>

#include "pigeon/parameter_validation.hpp"

namespace pigeon {
namespace {

// R = Rz(yaw) Ry(pitch) Rx(roll), body to inertial, as the plant's eq. (2).
Eigen::Matrix3d rotation_from_euler_angles(const Vector3& roll_pitch_yaw) noexcept {
  return (Eigen::AngleAxisd(roll_pitch_yaw.z(), Vector3::UnitZ()) *
          Eigen::AngleAxisd(roll_pitch_yaw.y(), Vector3::UnitY()) *
          Eigen::AngleAxisd(roll_pitch_yaw.x(), Vector3::UnitX()))
      .toRotationMatrix();
}

}  // namespace

std::string validate(const StateEstimatorParameters& p) { return declared_problem(p); }

StateEstimator::StateEstimator(const StateEstimatorParameters& parameters, const QuadrotorParameters& vehicle)
    : parameters_(parameters), vehicle_(vehicle) {
  const std::string problem = validate(parameters);
  if (!problem.empty()) throw std::invalid_argument(problem);
}

void StateEstimator::reset() noexcept {
  initialised_ = false;
  covariance_.setZero();
  settled_dt_ = kNotSettled;
  estimate_ = KinematicState();
}

Vector3 StateEstimator::produced_acceleration(const SensorSample& sample, const Vector3& velocity,
                                              double total_thrust) const noexcept {
  // What an accelerometer would report, modelled: thrust along the body z axis and the air drag on
  // the body (still air assumed), rotated into the inertial frame, minus gravity.
  const Eigen::Matrix3d body_to_inertial = rotation_from_euler_angles(sample.roll_pitch_yaw);
  const Vector3 body_velocity = body_to_inertial.transpose() * velocity;
  Vector3 body_force = -vehicle_.linear_drag.cwiseProduct(body_velocity);
  body_force.z() += total_thrust;
  return body_to_inertial * body_force / vehicle_.mass - Vector3(0.0, 0.0, kGravity);
}

const KinematicState& StateEstimator::update(const SensorSample& sample, double total_thrust, double dt) noexcept {
  if (!is_finite(sample.kinematics) || !sample.roll_pitch_yaw.allFinite() || !std::isfinite(total_thrust) ||
      !(std::isfinite(dt) && dt > 0.0)) {
    ++rejected_sample_count_;
    return estimate_;
  }
  if (parameters_.kind == StateEstimatorKind::None) {
    estimate_ = sample.kinematics;
    initialised_ = true;
    return estimate_;
  }
  const double position_variance = parameters_.position_stddev * parameters_.position_stddev;
  const double velocity_variance = parameters_.velocity_stddev * parameters_.velocity_stddev;
  if (!initialised_) {
    estimate_ = sample.kinematics;
    covariance_ << position_variance, 0.0, 0.0, velocity_variance;
    initialised_ = true;
    return estimate_;
  }
  // Predict over dt with the acceleration produced: x = F x + B a, P = F P F' + Q (white
  // acceleration noise).
  const Vector3 acceleration = produced_acceleration(sample, estimate_.velocity, total_thrust);
  estimate_.position += estimate_.velocity * dt + 0.5 * dt * dt * acceleration;
  estimate_.velocity += acceleration * dt;
  // The covariance and the gain depend on dt alone, not on the measurements. After some seconds at
  // one rate the covariance comes back to the bit it started the step with; from then on, at that
  // dt, every step computes the same gain and covariance again, so they are kept instead.
  if (settled_dt_ != dt) {
    const Eigen::Matrix2d previous_covariance = covariance_;
    Eigen::Matrix2d transition;
    transition << 1.0, dt, 0.0, 1.0;
    const double q = parameters_.acceleration_stddev * parameters_.acceleration_stddev;
    Eigen::Matrix2d process_noise;
    process_noise << 0.25 * dt * dt * dt * dt, 0.5 * dt * dt * dt, 0.5 * dt * dt * dt, dt * dt;
    covariance_ = transition * covariance_ * transition.transpose() + q * process_noise;
    // Correct with [position, velocity] (H = I): K = P (P + R)^-1, P = (I - K) P.
    Eigen::Matrix2d innovation_covariance = covariance_;
    innovation_covariance(0, 0) += position_variance;
    innovation_covariance(1, 1) += velocity_variance;
    gain_ = covariance_ * innovation_covariance.inverse();
    covariance_ = (Eigen::Matrix2d::Identity() - gain_) * covariance_;
    covariance_ = 0.5 * (covariance_ + covariance_.transpose());
    const bool unchanged = std::memcmp(covariance_.data(), previous_covariance.data(), sizeof(double) * 4) == 0;
    settled_dt_ = unchanged ? dt : kNotSettled;
  }
  for (int axis = 0; axis < 3; ++axis) {
    const Eigen::Vector2d innovation(sample.kinematics.position[axis] - estimate_.position[axis],
                                     sample.kinematics.velocity[axis] - estimate_.velocity[axis]);
    const Eigen::Vector2d correction = gain_ * innovation;
    estimate_.position[axis] += correction.x();
    estimate_.velocity[axis] += correction.y();
  }
  return estimate_;
}

}  // namespace pigeon
