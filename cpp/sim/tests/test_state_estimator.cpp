// The onboard state estimator on the plant: its error against the plant's ground truth, beside the
// raw measurement's, in hover, in a 1 m/s cruise and through a 3 m/s^2 manoeuvre, with the cascade
// flying on the estimate; the covariance kept once it settles; non-finite samples rejected; no
// allocation per update.
#include <cmath>
#include <cstdio>
#include <limits>

#include "allocation_counter.hpp"
#include "pigeon/quadrotor_plant.hpp"
#include "pigeon/sensor_model.hpp"
#include "pigeon/state_estimator.hpp"
#include "pigeon/vehicle_cascade.hpp"
#include "test_support.hpp"

using namespace pigeon;

namespace {

constexpr double kPhysicsDt = 1.0e-3;
constexpr int kRateDivision = 4;  // sensors, estimator and rate loop at 250 Hz
constexpr int kAttitudeDivision = 20;
constexpr int kOuterDivision = 50;  // the law's 20 Hz

enum class Manoeuvre { Hover, Cruise, Acceleration };

struct ErrorSums {
  double raw_position = 0.0, raw_velocity = 0.0, estimated_position = 0.0, estimated_velocity = 0.0;
  long samples = 0;
  double final_speed = 0.0;  // m/s, of the plant at the end
  double rms(double sum) const { return std::sqrt(sum / static_cast<double>(samples)); }
};

// The outer loop's command at time t: hold, track a 1 m/s reference, or +-3 m/s^2 along x.
Vector3 outer_command(Manoeuvre manoeuvre, double t, const KinematicState& estimate, const Vector3& start) {
  Vector3 reference = start, reference_velocity = Vector3::Zero(), feed_forward = Vector3::Zero();
  if (manoeuvre == Manoeuvre::Cruise) {
    reference_velocity = Vector3(1.0, 0.0, 0.0);
    reference = start + t * reference_velocity;
  }
  Vector3 command = -2.5 * (estimate.position - reference) - 2.8 * (estimate.velocity - reference_velocity);
  if (manoeuvre == Manoeuvre::Acceleration && t >= 5.0 && t < 9.0) {
    // Bang-bang along x: +3 for 1 s, -3 for 2 s, +3 for 1 s (back to rest); altitude still held.
    const double phase = t - 5.0;
    feed_forward.x() = (phase < 1.0 || phase >= 3.0) ? 3.0 : -3.0;
    command.x() = feed_forward.x();
    command.y() = -2.5 * (estimate.position.y() - start.y()) - 2.8 * estimate.velocity.y();
  }
  return command;
}

ErrorSums fly(Manoeuvre manoeuvre, std::uint64_t seed, double* largest_acceleration) {
  const Vector3 start(0.0, 0.0, 10.0);
  QuadrotorPlant plant;
  plant.reset_to_hover(start);
  CascadeParameters parameters;
  VehicleCascade cascade(QuadrotorParameters(), parameters);
  cascade.reset(0.0);
  SensorModel sensors(SensorNoiseParameters(), seed);
  Vector4 motor_commands = Vector4::Constant(plant.parameters().mass * kGravity / 4.0);
  SensorSample sample;
  ErrorSums sums;
  Vector3 previous_velocity = plant.state().velocity;
  *largest_acceleration = 0.0;
  const long steps = manoeuvre == Manoeuvre::Acceleration ? 12000 : 20000;
  for (long step = 0; step < steps; ++step) {
    const double t = step * kPhysicsDt;
    if (step % kRateDivision == 0) {
      sample = sensors.sample(plant.state(), kRateDivision * kPhysicsDt);
      const KinematicState& estimate = cascade.update_state_estimate(sample, kRateDivision * kPhysicsDt);
      // Scored after the first second (the filter settles) and, for the manoeuvre, over it only.
      const bool scored = t >= 1.0 && (manoeuvre != Manoeuvre::Acceleration || (t >= 5.0 && t < 9.5));
      if (scored) {
        const QuadrotorState& truth = plant.state();
        sums.raw_position += (sample.kinematics.position - truth.position).squaredNorm();
        sums.raw_velocity += (sample.kinematics.velocity - truth.velocity).squaredNorm();
        sums.estimated_position += (estimate.position - truth.position).squaredNorm();
        sums.estimated_velocity += (estimate.velocity - truth.velocity).squaredNorm();
        ++sums.samples;
        const Vector3 acceleration = (truth.velocity - previous_velocity) / (kRateDivision * kPhysicsDt);
        *largest_acceleration = std::fmax(*largest_acceleration, std::fabs(acceleration.x()));
      }
      previous_velocity = plant.state().velocity;
    }
    if (step % kOuterDivision == 0) {
      cascade.set_acceleration_command(outer_command(manoeuvre, t, cascade.state_estimate(), start));
    }
    if (step % kAttitudeDivision == 0) cascade.update_attitude(sample, kAttitudeDivision * kPhysicsDt);
    if (step % kRateDivision == 0) motor_commands = cascade.update_rate(sample, kRateDivision * kPhysicsDt);
    plant.step(motor_commands, Vector3::Zero(), kPhysicsDt);
  }
  sums.final_speed = plant.state().velocity.norm();
  return sums;
}

void test_error_against_ground_truth() {
  const char* names[] = {"hover", "1 m/s cruise", "3 m/s^2 manoeuvre"};
  const Manoeuvre manoeuvres[] = {Manoeuvre::Hover, Manoeuvre::Cruise, Manoeuvre::Acceleration};
  for (int m = 0; m < 3; ++m) {
    for (std::uint64_t seed = 1; seed <= 2; ++seed) {
      double largest_acceleration = 0.0;
      const ErrorSums sums = fly(manoeuvres[m], seed, &largest_acceleration);
      const double raw_position = sums.rms(sums.raw_position), raw_velocity = sums.rms(sums.raw_velocity);
      const double position = sums.rms(sums.estimated_position), velocity = sums.rms(sums.estimated_velocity);
      std::printf(
          "%s (seed %d): position RMS %.4f m (raw %.4f, ratio %.2f), velocity RMS %.4f m/s (raw %.4f, ratio %.2f)\n",
          names[m], static_cast<int>(seed), position, raw_position, position / raw_position, velocity, raw_velocity,
          velocity / raw_velocity);
      CHECK(position < raw_position);
      CHECK(velocity <= 0.5 * raw_velocity);
      std::printf("  speed at the end: %.2f m/s\n", sums.final_speed);
      if (manoeuvres[m] == Manoeuvre::Cruise) CHECK(std::fabs(sums.final_speed - 1.0) < 0.1);
      if (manoeuvres[m] == Manoeuvre::Hover) CHECK(sums.final_speed < 0.2);
      if (manoeuvres[m] == Manoeuvre::Acceleration) {
        std::printf("  largest |a_x| of the plant over the manoeuvre: %.2f m/s^2\n", largest_acceleration);
        CHECK(largest_acceleration > 2.7);  // the manoeuvre did reach 3 m/s^2
      }
    }
  }
}

void test_kind_none_is_the_measurement() {
  StateEstimatorParameters parameters;
  parameters.kind = StateEstimatorKind::None;
  StateEstimator estimator(parameters, QuadrotorParameters());
  SensorSample sample;
  for (int k = 0; k < 10; ++k) {
    sample.kinematics.position = Vector3(0.1 * k, -0.3, 2.0 + 0.01 * k * k);
    sample.kinematics.velocity = Vector3(1.0, 0.2 * k, -0.5);
    const KinematicState& estimate = estimator.update(sample, 14.2, 0.004);
    CHECK(estimate.position == sample.kinematics.position);
    CHECK(estimate.velocity == sample.kinematics.velocity);
  }
}

void test_non_finite_samples_are_rejected() {
  StateEstimator estimator{StateEstimatorParameters(), QuadrotorParameters()};
  SensorSample sample;
  sample.kinematics.position = Vector3(1.0, 2.0, 3.0);
  const double hover_thrust = QuadrotorParameters().mass * kGravity;
  for (int k = 0; k < 50; ++k) estimator.update(sample, hover_thrust, 0.004);
  const KinematicState before = estimator.estimate();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  SensorSample bad = sample;
  bad.kinematics.position.x() = nan;
  estimator.update(bad, hover_thrust, 0.004);
  bad = sample;
  bad.kinematics.velocity.z() = std::numeric_limits<double>::infinity();
  estimator.update(bad, hover_thrust, 0.004);
  bad = sample;
  bad.roll_pitch_yaw.y() = nan;
  estimator.update(bad, hover_thrust, 0.004);
  estimator.update(sample, nan, 0.004);
  estimator.update(sample, hover_thrust, nan);
  estimator.update(sample, hover_thrust, 0.0);
  CHECK(estimator.rejected_sample_count() == 6);
  CHECK(estimator.estimate().position == before.position);
  CHECK(estimator.estimate().velocity == before.velocity);
  CHECK(is_finite(estimator.estimate()));
  // And it goes on from there.
  estimator.update(sample, hover_thrust, 0.004);
  CHECK(is_finite(estimator.estimate()) && (estimator.estimate().position - sample.kinematics.position).norm() < 1e-3);
}

// The covariance depends on dt alone: once it stops changing it is kept, and a step at another dt
// computes it again (and a return to the first dt too). Compared bit for bit at every step with the
// recursion P = (I - K) (F P F' + Q), K = P (P + R)^-1 computed every time.
void test_settled_covariance_is_the_recursion() {
  const StateEstimatorParameters parameters;
  StateEstimator estimator(parameters, QuadrotorParameters());
  SensorSample sample;
  sample.kinematics.position = Vector3(1.0, 2.0, 3.0);
  const double hover_thrust = QuadrotorParameters().mass * kGravity;
  const double r_position = parameters.position_stddev * parameters.position_stddev;
  const double r_velocity = parameters.velocity_stddev * parameters.velocity_stddev;
  const double q = parameters.acceleration_stddev * parameters.acceleration_stddev;
  Eigen::Matrix2d expected;
  expected << r_position, 0.0, 0.0, r_velocity;
  estimator.update(sample, hover_thrust, 0.004);
  int differing = 0, settled_steps = 0;
  bool settled_at_the_end_of_each_part[3] = {false, false, false};
  for (int step = 1; step < 6000; ++step) {
    const double dt = (step >= 3000 && step < 3040) ? 0.001 : 0.004;
    Eigen::Matrix2d transition, process_noise;
    transition << 1.0, dt, 0.0, 1.0;
    process_noise << 0.25 * dt * dt * dt * dt, 0.5 * dt * dt * dt, 0.5 * dt * dt * dt, dt * dt;
    const Eigen::Matrix2d predicted = transition * expected * transition.transpose() + q * process_noise;
    Eigen::Matrix2d innovation = predicted;
    innovation(0, 0) += r_position;
    innovation(1, 1) += r_velocity;
    expected = (Eigen::Matrix2d::Identity() - predicted * innovation.inverse()) * predicted;
    expected = 0.5 * (expected + expected.transpose());
    estimator.update(sample, hover_thrust, dt);
    differing += estimator.position_variance() != expected(0, 0) || estimator.velocity_variance() != expected(1, 1);
    settled_steps += estimator.covariance_settled() ? 1 : 0;
    if (step == 2999 || step == 3039 || step == 5999) {
      settled_at_the_end_of_each_part[step == 2999 ? 0 : (step == 3039 ? 1 : 2)] = estimator.covariance_settled();
    }
  }
  std::printf("covariance: %d of 5999 steps settled, %d differ from the recursion\n", settled_steps, differing);
  CHECK(differing == 0);
  CHECK(settled_at_the_end_of_each_part[0] && !settled_at_the_end_of_each_part[1] &&
        settled_at_the_end_of_each_part[2]);
  CHECK(settled_steps > 2000);
}

void test_invalid_parameters_are_named() {
  StateEstimatorParameters parameters;
  parameters.velocity_stddev = -1.0;
  CHECK(validate(parameters).find("velocity_stddev") != std::string::npos);
  bool threw = false;
  try {
    StateEstimator estimator(parameters, QuadrotorParameters());
  } catch (const std::invalid_argument&) {
    threw = true;
  }
  CHECK(threw);
}

void test_no_allocation() {
  StateEstimator estimator{StateEstimatorParameters(), QuadrotorParameters()};
  SensorModel sensors(SensorNoiseParameters(), 7);
  QuadrotorPlant plant;
  plant.reset_to_hover(Vector3(0.0, 0.0, 5.0));
  const double hover_thrust = QuadrotorParameters().mass * kGravity;
  double checksum = 0.0;
  long long allocations = 0;
  {
    pigeon_test::AllocationCountingScope scope;
    for (int k = 0; k < 5000; ++k) {
      const SensorSample sample = sensors.sample(plant.state(), 0.004);
      checksum += estimator.update(sample, hover_thrust, 0.004).position.x();
    }
    allocations = scope.allocations();
  }
  std::printf("5000 estimator updates: %lld allocations (checksum %.3f)\n", allocations, checksum);
  CHECK(allocations == 0);
}

}  // namespace

int main() {
  test_error_against_ground_truth();
  test_kind_none_is_the_measurement();
  test_non_finite_samples_are_rejected();
  test_settled_covariance_is_the_recursion();
  test_invalid_parameters_are_named();
  test_no_allocation();
  return pigeon_test::test_exit_code();
}
