// Sensor models of the plant: RTK-like position/velocity noise, IMU-like attitude and body-rate
// noise with a random-walk gyro bias. Seeded and deterministic.
#pragma once

#include <cstdint>

#include "pigeon/math_types.hpp"
#include "pigeon/quadrotor_plant.hpp"
#include "pigeon/sensor_sample.hpp"
#include "pigeon/standard_normal_draws.hpp"

namespace pigeon {

struct SensorNoiseParameters {
  bool enabled = true;
  double position_stddev = 0.02;         // m
  double velocity_stddev = 0.05;         // m/s
  double attitude_stddev = 0.005;        // rad
  double rate_stddev = 0.01;             // rad/s
  double rate_bias_random_walk = 0.001;  // rad/s per sqrt(s)
};

class SensorModel {
 public:
  SensorModel(const SensorNoiseParameters& parameters, std::uint64_t seed);
  // dt is the time since the previous sample (for the bias random walk). No allocation.
  SensorSample sample(const QuadrotorState& truth, double dt) noexcept;

 private:
  SensorNoiseParameters parameters_;
  StandardNormalDraws normal_draws_;
  Vector3 rate_bias_ = Vector3::Zero();
};

}  // namespace pigeon
