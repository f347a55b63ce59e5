// Unit tests of the cascade's pieces: eq. (11) against R of eq. (2), its limits, the attitude loop
// (wrap, kinematics, rate limits, integrator bound) and the rate loop (PID shape after PX4's
// RateControl: derivative on the measurement, integrator frozen by the mixer, finite guards).
#include <cmath>
#include <stdexcept>

#include "pigeon/attitude_command.hpp"
#include "pigeon/attitude_controller.hpp"
#include "pigeon/quadrotor_plant.hpp"
#include "pigeon/rate_controller.hpp"
#include "test_support.hpp"

using namespace pigeon;

namespace {

constexpr double kMass = 1.45;
constexpr double kMaxTilt = 0.6;

Vector3 thrust_acceleration(const AttitudeSetpoint& setpoint) {
  const Matrix3 rotation = quaternion_from_euler_angles(setpoint.roll_pitch_yaw).toRotationMatrix();
  return rotation.col(2) * setpoint.collective_thrust / kMass - kGravity * Vector3::UnitZ();
}

void test_eq11_reproduces_command() {
  const Vector3 commands[] = {Vector3(0, 0, 0),        Vector3(2.0, 0, 0),      Vector3(0, -3.0, 1.0),
                              Vector3(1.5, 2.5, -2.0), Vector3(-4.0, 1.0, 3.0), Vector3(0.3, -0.2, -6.0)};
  const double yaws[] = {0.0, 0.7, -2.0, 3.1};
  for (const Vector3& command : commands) {
    for (double yaw : yaws) {
      const AttitudeSetpoint setpoint = attitude_from_acceleration(command, yaw, kMass, kMaxTilt);
      CHECK((thrust_acceleration(setpoint) - command).norm() < 1e-12);
      CHECK(setpoint.roll_pitch_yaw.z() == yaw);
      CHECK_NEAR(setpoint.collective_thrust, kMass * (command + kGravity * Vector3::UnitZ()).norm(), 1e-12);
    }
  }
  // Paper's signs: +x acceleration at zero yaw is a positive pitch, +y a negative roll.
  CHECK(attitude_from_acceleration(Vector3(1, 0, 0), 0.0, kMass, kMaxTilt).roll_pitch_yaw.y() > 0.0);
  CHECK(attitude_from_acceleration(Vector3(0, 1, 0), 0.0, kMass, kMaxTilt).roll_pitch_yaw.x() < 0.0);
}

void test_eq11_limits() {
  // Beyond max tilt: the thrust vector leans exactly max_tilt, its vertical part still holds altitude.
  for (double yaw : {0.0, 1.0, -2.5}) {
    const Vector3 command(30.0, -20.0, 0.5);
    const AttitudeSetpoint setpoint = attitude_from_acceleration(command, yaw, kMass, kMaxTilt);
    const Vector3 achieved = thrust_acceleration(setpoint) + kGravity * Vector3::UnitZ();
    CHECK_NEAR(std::acos(achieved.z() / achieved.norm()), kMaxTilt, 1e-12);
    CHECK_NEAR(achieved.z(), command.z() + kGravity, 1e-12);
    CHECK(std::fabs(setpoint.roll_pitch_yaw.x()) <= kMaxTilt && std::fabs(setpoint.roll_pitch_yaw.y()) <= kMaxTilt);
    // Same horizontal direction as asked.
    const Vector2 asked = command.head<2>().normalized();
    const Vector2 got = achieved.head<2>().normalized();
    CHECK((asked - got).norm() < 1e-12);
  }
  // A steep descent keeps 0.3 g of upward demand.
  const AttitudeSetpoint falling = attitude_from_acceleration(Vector3(0.0, 0.0, -50.0), 0.0, kMass, kMaxTilt);
  CHECK_NEAR(falling.collective_thrust, 0.3 * kGravity * kMass, 1e-12);
  CHECK(falling.roll_pitch_yaw.head<2>().isZero());
  const double nan = std::nan("");
  const AttitudeSetpoint garbage = attitude_from_acceleration(Vector3(nan, INFINITY, 1e300), nan, kMass, nan);
  CHECK(garbage.roll_pitch_yaw.allFinite() && std::isfinite(garbage.collective_thrust));
  const AttitudeSetpoint huge = attitude_from_acceleration(Vector3(1e308, -1e308, 1e308), 1e300, kMass, kMaxTilt);
  CHECK(huge.roll_pitch_yaw.allFinite() && std::isfinite(huge.collective_thrust));
}

void test_attitude_controller() {
  AttitudeControllerParameters parameters;
  parameters.integral.setZero();
  AttitudeController controller(parameters);
  const double dt = 0.02;
  Vector3 rates = controller.update(Vector3(0.1, -0.05, 0.0), Vector3::Zero(), dt);
  CHECK((rates - Vector3(0.8, -0.4, 0.0)).norm() < 1e-12);
  // Yaw error goes the short way round.
  rates = controller.update(Vector3(0.0, 0.0, 3.1), Vector3(0.0, 0.0, -3.1), dt);
  CHECK_NEAR(rates.z(), parameters.proportional.z() * (6.2 - 2.0 * kPi), 1e-12);
  // Euler-rate demand becomes body rates through eq. (3): yaw error while pitched.
  rates = controller.update(Vector3(0.0, 0.5, 0.1), Vector3(0.0, 0.5, 0.0), dt);
  const double yaw_rate = parameters.proportional.z() * 0.1;
  CHECK((rates - Vector3(-std::sin(0.5) * yaw_rate, 0.0, std::cos(0.5) * yaw_rate)).norm() < 1e-12);
  // Rate limits.
  rates = controller.update(Vector3(1.0, -1.0, 2.0), Vector3::Zero(), dt);
  CHECK((rates - Vector3(3.5, -3.5, 1.5)).norm() < 1e-12);
  // Non-finite input returns the last valid output.
  const Vector3 last = rates;
  CHECK(controller.update(Vector3(std::nan(""), 0.0, 0.0), Vector3::Zero(), dt) == last);
  CHECK(controller.update(Vector3::Zero(), Vector3::Zero(), std::nan("")) == last);

  // Bounded integrator.
  AttitudeController integrating{AttitudeControllerParameters()};
  for (int step = 0; step < 5000; ++step) rates = integrating.update(Vector3(0.01, 0.0, 0.0), Vector3::Zero(), dt);
  CHECK_NEAR(rates.x(), 8.0 * 0.01 + 0.3, 1e-12);
  integrating.reset();
  rates = integrating.update(Vector3(0.01, 0.0, 0.0), Vector3::Zero(), dt);
  CHECK_NEAR(rates.x(), 8.0 * 0.01, 1e-12);

  bool threw = false;
  try {
    parameters.max_rate.x() = 0.0;
    integrating.set_parameters(parameters);
  } catch (const std::invalid_argument& error) {
    threw = std::string(error.what()).rfind("AttitudeControllerParameters.max_rate: [0, 3.5, 1.5]", 0) == 0;
  }
  CHECK(threw);
}

void test_rate_controller() {
  RateControllerParameters parameters;
  RateController controller(parameters);
  const double dt = 0.004;
  // First update: no derivative (no previous measurement), no integral yet.
  Vector3 torque = controller.update(Vector3(1.0, 0.0, -0.5), Vector3::Zero(), dt);
  CHECK((torque - parameters.proportional.cwiseProduct(Vector3(1.0, 0.0, -0.5))).norm() < 1e-12);
  // A setpoint step adds P times the step and no derivative kick.
  controller.reset();
  controller.update(Vector3::Zero(), Vector3::Zero(), dt);
  torque = controller.update(Vector3(2.0, 0.0, 0.0), Vector3::Zero(), dt);
  CHECK_NEAR(torque.x(), parameters.proportional.x() * 2.0, 1e-12);
  // A measured rate change gives -D d(rate)/dt.
  controller.reset();
  controller.update(Vector3::Zero(), Vector3::Zero(), dt);
  const Vector3 integrator_before = controller.update(Vector3::Zero(), Vector3::Zero(), dt);
  torque = controller.update(Vector3::Zero(), Vector3(0.1, 0.0, 0.0), dt);
  CHECK_NEAR(torque.x() - integrator_before.x(),
             -parameters.proportional.x() * 0.1 - parameters.derivative.x() * 0.1 / dt, 1e-12);

  // Integrator: grows with a steady error, bounded by the limit.
  controller.reset();
  for (int step = 0; step < 20000; ++step)
    torque = controller.update(Vector3(1.0, 0.0, 0.0), Vector3(0.9, 0.0, 0.0), dt);
  CHECK_NEAR(torque.x(), parameters.proportional.x() * 0.1 + parameters.integrator_limit.x(), 1e-9);

  // Frozen in the saturated sense only.
  controller.reset();
  MixerOutput saturated;
  saturated.saturated = true;
  saturated.saturated_positive[0] = true;
  controller.set_saturation_status(saturated);
  for (int step = 0; step < 100; ++step) torque = controller.update(Vector3(0.5, 0.0, 0.0), Vector3(0.4, 0.0, 0.0), dt);
  CHECK_NEAR(torque.x(), parameters.proportional.x() * 0.1, 1e-12);
  for (int step = 0; step < 100; ++step) torque = controller.update(Vector3(0.3, 0.0, 0.0), Vector3(0.4, 0.0, 0.0), dt);
  CHECK(torque.x() < parameters.proportional.x() * -0.1 - 1e-3);  // the negative sense still integrates
  controller.set_saturation_status(MixerOutput());

  // Non-finite input: last valid torque, state untouched.
  const Vector3 last = controller.update(Vector3(0.2, 0.1, 0.0), Vector3::Zero(), dt);
  CHECK(controller.update(Vector3(INFINITY, 0.0, 0.0), Vector3::Zero(), dt) == last);
  CHECK(controller.update(Vector3::Zero(), Vector3(0.0, std::nan(""), 0.0), dt) == last);
  CHECK(controller.update(Vector3::Zero(), Vector3::Zero(), 0.0) == last);

  bool threw = false;
  try {
    parameters.integral.z() = -1.0;
    RateController invalid(parameters);
  } catch (const std::invalid_argument& error) {
    threw = std::string(error.what()).rfind("RateControllerParameters.integral: [0.2, 0.2, -1]", 0) == 0;
  }
  CHECK(threw);
}

}  // namespace

int main() {
  test_eq11_reproduces_command();
  test_eq11_limits();
  test_attitude_controller();
  test_rate_controller();
  return pigeon_test::test_exit_code();
}
