// Sensor noise of the plant's outputs: RTK-like position and velocity, IMU-like attitude, and body
// rates with white noise plus a random-walk bias. A fixed seed gives the same samples every run.
#include "pigeon/sensor_model.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace pigeon {
namespace {

constexpr int kDrawsPerSample = 15;  // five per axis

void require_stddev(double value, const char* field, const char* unit) {
  if (std::isfinite(value) && value >= 0.0) return;
  std::ostringstream message;
  message << "SensorNoiseParameters." << field << ": " << value << ": expected a non-negative number of " << unit;
  throw std::invalid_argument(message.str());
}

}  // namespace

SensorModel::SensorModel(const SensorNoiseParameters& parameters, std::uint64_t seed)
    : parameters_(parameters), normal_draws_(seed) {
  require_stddev(parameters.position_stddev, "position_stddev", "m");
  require_stddev(parameters.velocity_stddev, "velocity_stddev", "m/s");
  require_stddev(parameters.attitude_stddev, "attitude_stddev", "rad");
  require_stddev(parameters.rate_stddev, "rate_stddev", "rad/s");
  require_stddev(parameters.rate_bias_random_walk, "rate_bias_random_walk", "rad/s per sqrt(s)");
}

SensorSample SensorModel::sample(const QuadrotorState& truth, double dt) noexcept {
  SensorSample sample;
  sample.kinematics.position = truth.position;
  sample.kinematics.velocity = truth.velocity;
  sample.roll_pitch_yaw = euler_angles_from_quaternion(truth.attitude);
  sample.body_rates = truth.body_rates;
  if (!parameters_.enabled) return sample;

  // The draws in the order they are used (per axis: position, velocity, attitude, rate bias, rate).
  double draws[kDrawsPerSample];
  normal_draws_.fill(draws, kDrawsPerSample);
  const double bias_step = (dt > 0.0 && std::isfinite(dt)) ? parameters_.rate_bias_random_walk * std::sqrt(dt) : 0.0;
  for (int axis = 0; axis < 3; ++axis) {
    const double* axis_draws = draws + 5 * axis;
    sample.kinematics.position[axis] += parameters_.position_stddev * axis_draws[0];
    sample.kinematics.velocity[axis] += parameters_.velocity_stddev * axis_draws[1];
    sample.roll_pitch_yaw[axis] += parameters_.attitude_stddev * axis_draws[2];
    rate_bias_[axis] += bias_step * axis_draws[3];
    sample.body_rates[axis] += rate_bias_[axis] + parameters_.rate_stddev * axis_draws[4];
  }
  sample.roll_pitch_yaw.z() = wrapped_angle(sample.roll_pitch_yaw.z());
  return sample;
}

}  // namespace pigeon
