// The safety filter's margin counts on kCascadeTrackingLag: the time the paper's vehicle, through
// the cascade (eq. (11), attitude and rate loops, lagged motors), takes to reach 63 % of a step in
// the commanded horizontal acceleration. Measured here from the plant's ground truth; the test
// fails when the constant is shorter than what the plant does.
#include <cmath>
#include <cstdio>

#include "pigeon/loop_rates.hpp"
#include "pigeon/quadrotor_plant.hpp"
#include "pigeon/safety_filter.hpp"
#include "pigeon/sensor_model.hpp"
#include "pigeon/vehicle_cascade.hpp"
#include "test_support.hpp"

using namespace pigeon;

namespace {

// Seconds from the step until the horizontal acceleration (ground truth, along the step) first
// reaches 63 % of the commanded one.
double time_to_63_percent(const Vector3& step) {
  const QuadrotorParameters vehicle;
  QuadrotorPlant plant(vehicle);
  plant.reset_to_hover(Vector3(0.0, 0.0, 5.0), 0.0);
  VehicleCascade cascade(vehicle);
  cascade.reset(0.0);
  SensorNoiseParameters noise;
  noise.enabled = false;
  SensorModel sensors(noise, 1);
  const int physics_hz = 1000;
  const double dt = 1.0 / physics_hz;
  SensorSample sample;
  Vector4 motors = Vector4::Zero();
  cascade.set_acceleration_command(step);
  const Vector3 along = step.normalized();
  Vector3 previous_velocity = plant.state().velocity;
  for (int k = 0; k < 2 * physics_hz; ++k) {
    if (k % (physics_hz / kRateLoopHz) == 0) sample = sensors.sample(plant.state(), 1.0 / kRateLoopHz);
    if (k % (physics_hz / kAttitudeLoopHz) == 0) cascade.update_attitude(sample, 1.0 / kAttitudeLoopHz);
    if (k % (physics_hz / kRateLoopHz) == 0) motors = cascade.update_rate(sample, 1.0 / kRateLoopHz);
    plant.step(motors, Vector3::Zero(), dt);
    const Vector3 velocity = plant.state().velocity;
    const double acceleration = along.dot(velocity - previous_velocity) / dt;
    previous_velocity = velocity;
    if (acceleration >= 0.63 * step.norm()) return (k + 1) * dt;
  }
  return INFINITY;
}

void test_the_cascade_follows_u_within_the_lag_the_margin_assumes() {
  double slowest = 0.0;
  for (const Vector3& step : {Vector3(2.0, 0.0, 0.0), Vector3(0.0, 4.0, 0.0), Vector3(-3.5, 3.5, 0.0)}) {
    const double lag = time_to_63_percent(step);
    std::printf("cascade tracking lag for a step of %.1f m/s^2: %.3f s (assumed %.3f s)\n", step.norm(), lag,
                kCascadeTrackingLag);
    slowest = std::fmax(slowest, lag);
  }
  CHECK(slowest <= kCascadeTrackingLag);
  CHECK(slowest > 0.25 * kCascadeTrackingLag);  // the constant is not wildly pessimistic either
}

}  // namespace

int main() {
  test_the_cascade_follows_u_within_the_lag_the_margin_assumes();
  return pigeon_test::test_exit_code();
}
