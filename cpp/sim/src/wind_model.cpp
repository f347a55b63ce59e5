// Wind as a steady vector plus a first-order Gauss-Markov gust per axis, discretised exactly:
// gust <- a gust + stddev sqrt(1 - a^2) n with a = exp(-dt / time_constant), so the gust keeps its
// stationary standard deviation whatever the step. The gust starts drawn from that stationary law.
#include "pigeon/wind_model.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace pigeon {
WindModel::WindModel(const WindParameters& parameters, std::uint64_t seed)
    : parameters_(parameters), normal_draws_(seed) {
  if (!parameters.steady.allFinite()) {
    throw std::invalid_argument("WindParameters.steady: expected three finite numbers (m/s)");
  }
  std::ostringstream problem;
  if (!(std::isfinite(parameters.gust_stddev) && parameters.gust_stddev >= 0.0)) {
    problem << "WindParameters.gust_stddev: " << parameters.gust_stddev << ": expected a non-negative number of m/s";
  } else if (!(std::isfinite(parameters.gust_time_constant) && parameters.gust_time_constant > 0.0)) {
    problem << "WindParameters.gust_time_constant: " << parameters.gust_time_constant
            << ": expected a positive number of seconds";
  }
  if (!problem.str().empty()) throw std::invalid_argument(problem.str());
  if (parameters_.gust_stddev > 0.0) {
    for (int axis = 0; axis < 3; ++axis) gust_[axis] = parameters_.gust_stddev * normal_draws_.next();
  }
}

Vector3 WindModel::step(double dt) noexcept {
  if (parameters_.gust_stddev > 0.0 && dt > 0.0 && std::isfinite(dt)) {
    const double correlation = std::exp(-dt / parameters_.gust_time_constant);
    const double innovation = parameters_.gust_stddev * std::sqrt(1.0 - correlation * correlation);
    for (int axis = 0; axis < 3; ++axis) gust_[axis] = correlation * gust_[axis] + innovation * normal_draws_.next();
  }
  return parameters_.steady + gust_;
}

}  // namespace pigeon
