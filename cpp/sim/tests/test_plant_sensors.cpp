// Tests of the sensor and wind models: pass-through without noise, seeded determinism, the noise
// and bias statistics, the gust process's stationary spread and correlation time, validation.
#include <cmath>
#include <stdexcept>
#include <vector>

#include "pigeon/sensor_model.hpp"
#include "pigeon/wind_model.hpp"
#include "test_support.hpp"

using namespace pigeon;

namespace {

QuadrotorState sample_truth() {
  QuadrotorState truth;
  truth.position = Vector3(1.0, 2.0, 3.0);
  truth.velocity = Vector3(-0.5, 0.25, 0.1);
  truth.attitude = quaternion_from_euler_angles(Vector3(0.1, -0.2, 3.14));
  truth.body_rates = Vector3(0.3, -0.1, 0.05);
  return truth;
}

void test_noise_off_is_truth() {
  SensorNoiseParameters parameters;
  parameters.enabled = false;
  SensorModel model(parameters, 3);
  const QuadrotorState truth = sample_truth();
  const SensorSample sample = model.sample(truth, 0.001);
  CHECK(sample.kinematics.position == truth.position);
  CHECK(sample.kinematics.velocity == truth.velocity);
  CHECK(sample.body_rates == truth.body_rates);
  CHECK((sample.roll_pitch_yaw - Vector3(0.1, -0.2, 3.14)).norm() < 1e-12);
}

void test_seeded_and_deterministic() {
  const QuadrotorState truth = sample_truth();
  SensorModel first(SensorNoiseParameters(), 11), second(SensorNoiseParameters(), 11),
      other(SensorNoiseParameters(), 12);
  bool all_equal = true, any_differs = false;
  for (int step = 0; step < 100; ++step) {
    const SensorSample a = first.sample(truth, 0.001), b = second.sample(truth, 0.001), c = other.sample(truth, 0.001);
    all_equal = all_equal && a.kinematics.position == b.kinematics.position && a.body_rates == b.body_rates &&
                a.roll_pitch_yaw == b.roll_pitch_yaw && a.kinematics.velocity == b.kinematics.velocity;
    any_differs = any_differs || a.kinematics.position != c.kinematics.position;
    // Yaw near pi stays wrapped into [-pi, pi].
    CHECK(std::fabs(a.roll_pitch_yaw.z()) <= kPi);
  }
  CHECK(all_equal);
  CHECK(any_differs);
}

void test_noise_statistics() {
  const SensorNoiseParameters parameters;
  SensorModel model(parameters, 5);
  const QuadrotorState truth = sample_truth();
  const int count = 40000;
  double position_sum = 0.0, position_squares = 0.0, velocity_squares = 0.0, attitude_squares = 0.0;
  for (int step = 0; step < count; ++step) {
    const SensorSample sample = model.sample(truth, 0.0);  // dt 0: the bias stays at zero
    const double position_error = sample.kinematics.position.x() - truth.position.x();
    position_sum += position_error;
    position_squares += position_error * position_error;
    const double velocity_error = sample.kinematics.velocity.y() - truth.velocity.y();
    velocity_squares += velocity_error * velocity_error;
    const double roll_error = sample.roll_pitch_yaw.x() - 0.1;
    attitude_squares += roll_error * roll_error;
  }
  CHECK(std::fabs(position_sum / count) < 4.0 * parameters.position_stddev / std::sqrt(count));
  CHECK_NEAR(std::sqrt(position_squares / count), parameters.position_stddev, 0.03 * parameters.position_stddev);
  CHECK_NEAR(std::sqrt(velocity_squares / count), parameters.velocity_stddev, 0.03 * parameters.velocity_stddev);
  CHECK_NEAR(std::sqrt(attitude_squares / count), parameters.attitude_stddev, 0.03 * parameters.attitude_stddev);
}

void test_rate_bias_random_walk() {
  // Only the bias: after T seconds its spread across vehicles is random_walk * sqrt(T).
  SensorNoiseParameters parameters;
  parameters.rate_stddev = 0.0;
  const QuadrotorState truth = sample_truth();
  const int vehicles = 800, steps = 400;
  const double dt = 0.0025;
  double squares = 0.0;
  for (int vehicle = 0; vehicle < vehicles; ++vehicle) {
    SensorModel model(parameters, 1000 + vehicle);
    SensorSample sample;
    for (int step = 0; step < steps; ++step) sample = model.sample(truth, dt);
    const double bias = sample.body_rates.z() - truth.body_rates.z();
    squares += bias * bias;
  }
  const double expected = parameters.rate_bias_random_walk * std::sqrt(steps * dt);
  CHECK_NEAR(std::sqrt(squares / vehicles), expected, 0.1 * expected);
}

void test_wind() {
  WindParameters parameters;
  parameters.steady = Vector3(3.0, -1.0, 0.2);
  WindModel steady(parameters, 1);
  for (int step = 0; step < 10; ++step) CHECK(steady.step(0.01) == parameters.steady);

  parameters.gust_stddev = 0.8;
  parameters.gust_time_constant = 2.0;
  WindModel gusty(parameters, 9), twin(parameters, 9);
  const double dt = 0.05;
  const int count = 200000;  // 5000 time constants
  const int lag = static_cast<int>(parameters.gust_time_constant / dt);
  std::vector<double> gust(count);
  double squares = 0.0;
  bool deterministic = true;
  for (int step = 0; step < count; ++step) {
    const Vector3 wind = gusty.step(dt);
    deterministic = deterministic && wind == twin.step(dt);
    gust[step] = wind.x() - parameters.steady.x();
    squares += gust[step] * gust[step];
  }
  double lagged = 0.0;
  for (int step = lag; step < count; ++step) lagged += gust[step] * gust[step - lag];
  const double variance = squares / count;
  CHECK(deterministic);
  CHECK_NEAR(std::sqrt(variance), parameters.gust_stddev, 0.05 * parameters.gust_stddev);
  CHECK_NEAR(lagged / (count - lag) / variance, std::exp(-1.0), 0.05);
}

void test_validation() {
  bool threw = false;
  try {
    SensorNoiseParameters parameters;
    parameters.velocity_stddev = -0.1;
    SensorModel model(parameters, 1);
  } catch (const std::invalid_argument& error) {
    threw = std::string(error.what()).rfind("SensorNoiseParameters.velocity_stddev: -0.1", 0) == 0;
  }
  CHECK(threw);
  threw = false;
  try {
    WindParameters parameters;
    parameters.gust_time_constant = 0.0;
    WindModel model(parameters, 1);
  } catch (const std::invalid_argument& error) {
    threw = std::string(error.what()).rfind("WindParameters.gust_time_constant: 0", 0) == 0;
  }
  CHECK(threw);
}

}  // namespace

int main() {
  test_noise_off_is_truth();
  test_seeded_and_deterministic();
  test_noise_statistics();
  test_rate_bias_random_walk();
  test_wind();
  test_validation();
  return pigeon_test::test_exit_code();
}
