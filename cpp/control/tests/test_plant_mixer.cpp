// Tests of the X-configuration mixer: forces() inverts mix() exactly when nothing saturates, and
// saturation keeps roll/pitch first, then yaw, then collective, with per-axis flags.
#include <cmath>
#include <random>

#include "pigeon/motor_mixer.hpp"
#include "test_support.hpp"

using namespace pigeon;

namespace {

const QuadrotorParameters kVehicle;
const double kMaxThrust = kVehicle.max_motor_thrust();

void produced(const MotorMixer& mixer, const MixerOutput& output, double* thrust, Vector3* torque) {
  mixer.forces(output.motor_thrusts, thrust, torque);
}

bool any_axis_flag(const MixerOutput& output) {
  for (int axis = 0; axis < 3; ++axis) {
    if (output.saturated_positive[axis] || output.saturated_negative[axis]) return true;
  }
  return false;
}

bool within_limits(const MixerOutput& output) {
  return (output.motor_thrusts.array() >= 0.0).all() && (output.motor_thrusts.array() <= kMaxThrust).all();
}

void test_inverse_when_unsaturated() {
  const MotorMixer mixer(kVehicle);
  std::mt19937_64 generator(7);
  std::uniform_real_distribution<double> thrust_draw(8.0, 26.0), torque_draw(-0.2, 0.2), yaw_draw(-0.02, 0.02);
  int checked = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const double thrust = thrust_draw(generator);
    const Vector3 torque(torque_draw(generator), torque_draw(generator), yaw_draw(generator));
    const MixerOutput output = mixer.mix(thrust, torque);
    if (output.saturated) continue;
    ++checked;
    double back_thrust;
    Vector3 back_torque;
    produced(mixer, output, &back_thrust, &back_torque);
    CHECK_NEAR(back_thrust, thrust, 1e-12);
    CHECK((back_torque - torque).norm() < 1e-12);
    CHECK(!any_axis_flag(output));
  }
  CHECK(checked > 1500);
}

void test_motor_layout() {
  // Order: 0 front-right, 1 rear-left, 2 front-left, 3 rear-right; 0 and 1 spin CCW.
  const MotorMixer mixer(kVehicle);
  double thrust;
  Vector3 torque;
  mixer.forces(Vector4(1.0, 0.0, 0.0, 0.0), &thrust, &torque);
  CHECK(torque.x() < 0.0 && torque.y() < 0.0 && torque.z() < 0.0);  // right side, front, CCW rotor
  mixer.forces(Vector4(0.0, 0.0, 1.0, 0.0), &thrust, &torque);
  CHECK(torque.x() > 0.0 && torque.y() < 0.0 && torque.z() > 0.0);
  const double arm_offset = kVehicle.arm_length() / std::sqrt(2.0);
  CHECK_NEAR(torque.x(), arm_offset, 1e-15);
  CHECK_NEAR(torque.z(), kVehicle.drag_torque_coefficient / kVehicle.thrust_coefficient, 1e-15);
  CHECK_NEAR(thrust, 1.0, 1e-15);
}

void test_roll_saturation_keeps_direction() {
  const MotorMixer mixer(kVehicle);
  const MixerOutput output = mixer.mix(14.0, Vector3(3.0, 1.0, 0.0));
  CHECK(output.saturated);
  CHECK(output.saturated_positive[0] && output.saturated_positive[1]);
  CHECK(!output.saturated_negative[0] && !output.saturated_negative[1]);
  CHECK(!output.saturated_positive[2] && !output.saturated_negative[2]);
  CHECK(within_limits(output));
  double thrust;
  Vector3 torque;
  produced(mixer, output, &thrust, &torque);
  CHECK_NEAR(torque.x() / torque.y(), 3.0, 1e-9);
  // The whole range is used: the largest motor at max, the smallest at zero.
  CHECK_NEAR(output.motor_thrusts.maxCoeff(), kMaxThrust, 1e-9);
  CHECK_NEAR(output.motor_thrusts.minCoeff(), 0.0, 1e-9);

  const MixerOutput negative = mixer.mix(14.0, Vector3(0.0, -5.0, 0.0));
  CHECK(negative.saturated_negative[1] && !negative.saturated_positive[1]);
  CHECK(!negative.saturated_negative[0] && !negative.saturated_positive[0]);
}

void test_yaw_gives_way_to_roll() {
  const MotorMixer mixer(kVehicle);
  const Vector3 demanded(0.5, 0.0, 0.3);
  const MixerOutput output = mixer.mix(14.0, demanded);
  CHECK(output.saturated);
  CHECK(output.saturated_positive[2] && !output.saturated_negative[2]);
  CHECK(!output.saturated_positive[0] && !output.saturated_negative[0]);
  CHECK(within_limits(output));
  double thrust;
  Vector3 torque;
  produced(mixer, output, &thrust, &torque);
  CHECK_NEAR(torque.x(), demanded.x(), 1e-12);
  CHECK_NEAR(torque.y(), 0.0, 1e-12);
  CHECK(torque.z() > 0.0 && torque.z() < demanded.z());
  // Yaw got all the room that was left: the spread is the full range.
  CHECK_NEAR(output.motor_thrusts.maxCoeff() - output.motor_thrusts.minCoeff(), kMaxThrust, 1e-9);

  const MixerOutput negative = mixer.mix(14.0, Vector3(0.0, 0.0, -0.3));
  CHECK(negative.saturated_negative[2] && !negative.saturated_positive[2]);
}

void test_collective_gives_way_last() {
  const MotorMixer mixer(kVehicle);
  const Vector3 demanded(0.3, -0.2, 0.01);
  double thrust;
  Vector3 torque;

  const MixerOutput high = mixer.mix(40.0, demanded);
  CHECK(high.saturated && !any_axis_flag(high) && within_limits(high));
  produced(mixer, high, &thrust, &torque);
  CHECK((torque - demanded).norm() < 1e-12);
  CHECK(thrust < 4.0 * kMaxThrust && thrust > 20.0);

  const MixerOutput low = mixer.mix(0.0, demanded);
  CHECK(low.saturated && !any_axis_flag(low) && within_limits(low));
  produced(mixer, low, &thrust, &torque);
  CHECK((torque - demanded).norm() < 1e-12);
  CHECK(thrust > 0.0);
  CHECK_NEAR(low.motor_thrusts.minCoeff(), 0.0, 1e-12);
}

void test_non_finite_input() {
  const MotorMixer mixer(kVehicle);
  const double nan = std::nan("");
  const MixerOutput output = mixer.mix(nan, Vector3(nan, 0.1, INFINITY));
  CHECK(output.motor_thrusts.allFinite());
  CHECK(output.saturated);
  CHECK(within_limits(output));
}

}  // namespace

int main() {
  test_inverse_when_unsaturated();
  test_motor_layout();
  test_roll_saturation_keeps_direction();
  test_yaw_gives_way_to_roll();
  test_collective_gives_way_last();
  test_non_finite_input();
  return pigeon_test::test_exit_code();
}
