// Closed-loop tests of the cascade on the plant, with the loops at exact divisions of a 1 kHz
// physics step (rate every 4 steps, attitude every 20, outer position hold every 50). The outer loop
// U = -2.5 (p - p_ref) - 2.8 v stands in for the distributed law. Errors come from the plant's state.
#include <cmath>
#include <cstdio>

#include "pigeon/quadrotor_plant.hpp"
#include "pigeon/sensor_model.hpp"
#include "pigeon/vehicle_cascade.hpp"
#include "test_support.hpp"

using namespace pigeon;

namespace {

constexpr double kPhysicsDt = 1.0e-3;
constexpr int kRateDivision = 4;
constexpr int kAttitudeDivision = 20;
constexpr int kOuterDivision = 50;

struct ClosedLoop {
  QuadrotorPlant plant;
  VehicleCascade cascade;
  SensorModel sensors;
  Vector4 motor_commands;
  long step_count = 0;
  bool position_hold = true;
  Vector3 position_reference = Vector3::Zero();

  ClosedLoop(const Vector3& start, bool noise, std::uint64_t seed)
      : cascade(QuadrotorParameters()), sensors(noise_parameters(noise), seed) {
    plant.reset_to_hover(start);
    position_reference = start;
    motor_commands = Vector4::Constant(plant.parameters().mass * kGravity / 4.0);
  }

  static SensorNoiseParameters noise_parameters(bool noise) {
    SensorNoiseParameters parameters;
    parameters.enabled = noise;
    return parameters;
  }

  void step() {
    const SensorSample sample = sensors.sample(plant.state(), kPhysicsDt);
    if (position_hold && step_count % kOuterDivision == 0) {
      cascade.set_acceleration_command(-2.5 * (sample.kinematics.position - position_reference) -
                                       2.8 * sample.kinematics.velocity);
    }
    if (step_count % kAttitudeDivision == 0) cascade.update_attitude(sample, kAttitudeDivision * kPhysicsDt);
    if (step_count % kRateDivision == 0) motor_commands = cascade.update_rate(sample, kRateDivision * kPhysicsDt);
    plant.step(motor_commands, Vector3::Zero(), kPhysicsDt);
    ++step_count;
  }
};

double worst_hover_error(bool noise, std::uint64_t seed) {
  const Vector3 start(1.0, -2.0, 10.0);
  ClosedLoop loop(start, noise, seed);
  double worst = 0.0;
  for (int step = 0; step < 20000; ++step) {
    loop.step();
    worst = std::fmax(worst, (loop.plant.state().position - start).norm());
  }
  return worst;
}

void test_hover() {
  const double clean = worst_hover_error(false, 1);
  std::printf("hover 20 s without noise: worst error %.3g m\n", clean);
  CHECK(clean < 0.05);
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const double noisy = worst_hover_error(true, seed);
    std::printf("hover 20 s with default noise (seed %d): worst error %.3f m\n", static_cast<int>(seed), noisy);
    CHECK(noisy < 0.3);
    CHECK(noisy > 1e-3);  // the noise did reach the loop
  }
}

void test_recovers_from_a_kick() {
  const Vector3 start(0.0, 0.0, 10.0);
  ClosedLoop loop(start, false, 1);
  QuadrotorState kicked = loop.plant.state();
  kicked.velocity = Vector3(0.4, -0.3, 0.2);
  kicked.body_rates = Vector3(0.8, -0.5, 0.3);
  loop.plant.set_state(kicked);
  double worst = 0.0;
  for (int step = 0; step < 10000; ++step) {
    loop.step();
    worst = std::fmax(worst, (loop.plant.state().position - start).norm());
  }
  const double final_error = (loop.plant.state().position - start).norm();
  std::printf("kicked hover: worst error %.3f m, after 10 s %.2g m\n", worst, final_error);
  CHECK(worst < 0.5);
  CHECK(final_error < 0.01);
  CHECK(loop.plant.state().body_rates.norm() < 1e-3);
}

void test_horizontal_step() {
  for (const Vector3& direction :
       {Vector3(1.0, 0.0, 0.0), Vector3(0.0, -1.0, 0.0), Vector3(std::sqrt(0.5), std::sqrt(0.5), 0.0)}) {
    const Vector3 start(0.0, 0.0, 5.0);
    ClosedLoop loop(start, false, 1);
    loop.position_reference = start + direction;
    double peak = 0.0, time_to_90_percent = -1.0, worst_altitude_error = 0.0;
    for (int step = 0; step < 15000; ++step) {
      loop.step();
      const double progress = (loop.plant.state().position - start).dot(direction);
      peak = std::fmax(peak, progress);
      if (time_to_90_percent < 0.0 && progress >= 0.9) time_to_90_percent = loop.step_count * kPhysicsDt;
      worst_altitude_error = std::fmax(worst_altitude_error, std::fabs(loop.plant.state().position.z() - start.z()));
    }
    const double final_error = (loop.plant.state().position - loop.position_reference).norm();
    std::printf(
        "1 m step along (%.2f, %.2f): overshoot %.1f %%, 90 %% at %.2f s, altitude error %.3f m, final error %.2g m\n",
        direction.x(), direction.y(), 100.0 * (peak - 1.0), time_to_90_percent, worst_altitude_error, final_error);
    CHECK(peak - 1.0 < 0.25);
    CHECK(time_to_90_percent > 0.0 && time_to_90_percent < 5.0);
    CHECK(final_error < 0.01);
    CHECK(worst_altitude_error < 0.05);
  }
}

// Attitude loop alone: U chosen so that eq. (11) asks for the angle, thrust at hover.
void attitude_step(int axis, double target, double* rise_time, double* overshoot) {
  ClosedLoop loop(Vector3(0.0, 0.0, 20.0), false, 1);
  loop.position_hold = false;
  const double lateral = kGravity * std::tan(target);
  loop.cascade.set_acceleration_command(axis == 0 ? Vector3(0.0, -lateral, 0.0) : Vector3(lateral, 0.0, 0.0));
  CHECK_NEAR(loop.cascade.attitude_setpoint().roll_pitch_yaw[axis], target, 1e-12);
  *rise_time = -1.0;
  double peak = 0.0;
  for (int step = 0; step < 1500; ++step) {
    loop.step();
    const double angle = euler_angles_from_quaternion(loop.plant.state().attitude)[axis];
    if (*rise_time < 0.0 && angle >= 0.9 * target) *rise_time = loop.step_count * kPhysicsDt;
    peak = std::fmax(peak, angle);
  }
  *overshoot = (peak - target) / target;
}

void test_attitude_steps() {
  for (int axis = 0; axis < 2; ++axis) {
    double rise_time = 0.0, overshoot = 0.0;
    attitude_step(axis, 0.3, &rise_time, &overshoot);
    std::printf("%s step 0.3 rad: 90 %% rise %.3f s, overshoot %.1f %%\n", axis == 0 ? "roll" : "pitch", rise_time,
                100.0 * overshoot);
    CHECK(rise_time > 0.0 && rise_time < 0.3);
    CHECK(overshoot < 0.15);
  }
}

void test_yaw_hold() {
  const Vector3 start(0.0, 0.0, 5.0);
  ClosedLoop loop(start, false, 1);
  loop.cascade.reset(0.5);
  for (int step = 0; step < 5000; ++step) loop.step();
  const double yaw = euler_angles_from_quaternion(loop.plant.state().attitude).z();
  std::printf("yaw hold 0.5 rad after 5 s: %.4f rad, position error %.3g m\n", yaw,
              (loop.plant.state().position - start).norm());
  CHECK_NEAR(yaw, 0.5, 0.01);
  CHECK((loop.plant.state().position - start).norm() < 0.05);
}

void test_non_finite_command_keeps_setpoint() {
  VehicleCascade cascade{QuadrotorParameters()};
  cascade.set_acceleration_command(Vector3(1.0, 0.0, 0.0));
  const AttitudeSetpoint before = cascade.attitude_setpoint();
  cascade.set_acceleration_command(Vector3(std::nan(""), 0.0, 0.0));
  CHECK(cascade.attitude_setpoint().roll_pitch_yaw == before.roll_pitch_yaw);
  SensorSample garbage;
  garbage.body_rates.x() = std::nan("");
  garbage.roll_pitch_yaw.y() = INFINITY;
  cascade.update_attitude(garbage, 0.02);
  CHECK(cascade.rate_setpoint().allFinite());
  CHECK(cascade.update_rate(garbage, 0.004).allFinite());
}

}  // namespace

int main() {
  test_hover();
  test_recovers_from_a_kick();
  test_horizontal_step();
  test_attitude_steps();
  test_yaw_hold();
  test_non_finite_command_keeps_setpoint();
  return pigeon_test::test_exit_code();
}
