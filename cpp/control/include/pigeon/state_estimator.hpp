// The onboard state estimator: a linear Kalman filter of position and velocity, as a flight
// controller's estimator (PX4's EKF2) hands the companion computer a filtered state instead of raw
// RTK fixes. It predicts with the acceleration the vehicle is producing (thrust along the measured
// attitude, minus gravity and drag) and corrects with each position and velocity measurement.
// Shaped like the other components: parameters validated once, update() neither allocates nor
// throws, non-finite samples rejected (counted, the estimate held).
#pragma once

#include <cstdint>
#include <string>

#include "pigeon/math_types.hpp"
#include "pigeon/parameter_declaration.hpp"
#include "pigeon/quadrotor_parameters.hpp"
#include "pigeon/sensor_sample.hpp"

namespace pigeon {

enum class StateEstimatorKind {
  Kalman,  // the filter
  None,    // the raw measurement, unchanged (the numbers before the estimator existed)
};

struct StateEstimatorParameters {
  StateEstimatorKind kind = StateEstimatorKind::Kalman;
  double position_stddev = 0.02;     // m, of one position measurement
  double velocity_stddev = 0.05;     // m/s, of one velocity measurement
  double acceleration_stddev = 0.5;  // m/s^2, what the prediction misses (wind, motor lag), white
};

// Empty when valid; otherwise "field: value: what was expected".
std::string validate(const StateEstimatorParameters& parameters);

template <>
struct ParameterDeclaration<StateEstimatorParameters> {
  static constexpr const char* type_name = "StateEstimatorParameters";
  static constexpr const char* description = "The onboard Kalman filter of position and velocity.";
  template <typename Visit>
  static constexpr void fields(Visit&& visit) {
    using P = StateEstimatorParameters;
    visit(choice("kind", &P::kind, {"kalman", "none"}, "what the law flies on: the filter, or the raw samples")
              .in_scenario("/sensors.estimator"));
    visit(field("position_stddev", &P::position_stddev, "m", above(0.0),
                "of one position measurement (default: the sensors')"));
    visit(field("velocity_stddev", &P::velocity_stddev, "m/s", above(0.0),
                "of one velocity measurement (default: the sensors')"));
    visit(field("acceleration_stddev", &P::acceleration_stddev, "m/s^2", above(0.0),
                "what the prediction misses (wind, motor lag), white"));
  }
};

class StateEstimator {
 public:
  // Throws std::invalid_argument naming the field when the parameters are invalid.
  StateEstimator(const StateEstimatorParameters& parameters, const QuadrotorParameters& vehicle);
  // Forgets the estimate: the next accepted sample initialises it.
  void reset() noexcept;

  // One measurement, dt after the previous one, while the motors produced total_thrust (N).
  // Returns the estimate (the measurement itself with kind None).
  const KinematicState& update(const SensorSample& sample, double total_thrust, double dt) noexcept;

  const KinematicState& estimate() const { return estimate_; }
  bool initialised() const { return initialised_; }
  // Position variance of the estimate on each axis (m^2): the filter's own error bound.
  double position_variance() const { return covariance_(0, 0); }
  double velocity_variance() const { return covariance_(1, 1); }
  // The covariance came back to the same bits at the last step, at the dt it had: until dt
  // changes, the covariance and the gain are kept, not computed again.
  bool covariance_settled() const { return settled_dt_ != kNotSettled; }
  std::uint64_t rejected_sample_count() const { return rejected_sample_count_; }

 private:
  Vector3 produced_acceleration(const SensorSample& sample, const Vector3& velocity,
                                double total_thrust) const noexcept;

  StateEstimatorParameters parameters_;
  QuadrotorParameters vehicle_;
  KinematicState estimate_;
  // The three axes share the model, the rates and the noise, so they share one 2x2 covariance of
  // [position, velocity].
  Eigen::Matrix2d covariance_ = Eigen::Matrix2d::Zero();
  // The gain of the last step that computed one, and the dt at which the covariance no longer
  // changes (kNotSettled until it stops changing).
  static constexpr double kNotSettled = -1.0;
  Eigen::Matrix2d gain_ = Eigen::Matrix2d::Zero();
  double settled_dt_ = kNotSettled;
  bool initialised_ = false;
  std::uint64_t rejected_sample_count_ = 0;
};

}  // namespace pigeon
