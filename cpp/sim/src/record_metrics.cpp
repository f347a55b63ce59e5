// RecordMetricsAccumulator: each sample's pairs through a RangeIndex whose range starts from the
// last sample's smallest separation, widened only when no pair is found close enough to be sure.
#include "pigeon/record_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "pigeon/range_index.hpp"

namespace pigeon {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
// numpy's pairwise summation: rows of at most this many values are summed with eight accumulators.
constexpr std::size_t kPairwiseBlock = 128;
// A sample's smallest separation is accepted from a range index of range R once it is below
// R / this: every pair the index left out is then farther apart, whatever the rounding of its test
// (a few units in the last place of the squared distance, far inside this margin).
constexpr double kRangeOverAcceptedMinimum = 1.001;
// A sample's first range: this many times the last sample's smallest separation (vehicles move
// little between samples: a few cm at 50 Hz), never below the contact range. Each vehicle's query
// then meets a handful of others.
constexpr double kRangeOverPreviousMinimum = 1.25;
constexpr double kRangeGrowth = 4.0;

// (a0 + a1) + a2, as numpy's add.reduce over a last axis of three.
double sum_of_squares(double x, double y, double z) noexcept { return (x * x + y * y) + z * z; }

double distance_between(const Vector3& a, const Vector3& b) noexcept {
  return std::sqrt(sum_of_squares(a.x() - b.x(), a.y() - b.y(), a.z() - b.z()));
}

// The diagonal of the box holding the sample's finite positions (0 for none).
double extent_of(const std::vector<Vector3>& points) {
  Vector3 lowest = Vector3::Constant(kInfinity), highest = Vector3::Constant(-kInfinity);
  for (const Vector3& point : points) {
    if (!point.allFinite()) continue;
    lowest = lowest.cwiseMin(point);
    highest = highest.cwiseMax(point);
  }
  return (highest - lowest).allFinite() ? (highest - lowest).norm() : 0.0;
}

bool any_positive(const int* values, std::size_t count) {
  return values != nullptr && std::any_of(values, values + count, [](int value) { return value > 0; });
}

double contact_range(const MetricsSettings& settings) {
  return settings.vehicle_radius > 0.0 ? 4.0 * settings.vehicle_radius : 1.0;
}

}  // namespace

double numpy_pairwise_sum(const double* values, std::size_t count) noexcept {
  if (count < 8) {
    double sum = 0.0;
    for (std::size_t k = 0; k < count; ++k) sum += values[k];
    return sum;
  }
  if (count <= kPairwiseBlock) {
    double partial[8];
    for (int lane = 0; lane < 8; ++lane) partial[lane] = values[lane];
    std::size_t k = 8;
    for (; k < count - count % 8; k += 8) {
      for (int lane = 0; lane < 8; ++lane) partial[lane] += values[k + static_cast<std::size_t>(lane)];
    }
    double sum = ((partial[0] + partial[1]) + (partial[2] + partial[3])) +
                 ((partial[4] + partial[5]) + (partial[6] + partial[7]));
    for (; k < count; ++k) sum += values[k];
    return sum;
  }
  std::size_t half = count / 2;
  half -= half % 8;
  return numpy_pairwise_sum(values, half) + numpy_pairwise_sum(values + half, count - half);
}

RecordMetricsAccumulator::RecordMetricsAccumulator(std::size_t vehicle_count, const MetricsSettings& settings)
    : vehicle_count_(vehicle_count), settings_(settings), previous_separation_(0.0) {
  if (vehicle_count == 0) throw std::invalid_argument("positions: no vehicles: expected at least one");
  if (!(settings.vehicle_radius >= 0.0) || !std::isfinite(settings.vehicle_radius)) {
    throw std::invalid_argument("vehicle_radius: expected a finite number >= 0");
  }
  index_ = std::make_unique<RangeIndex>(static_cast<int>(vehicle_count), contact_range(settings));
  points_.resize(vehicle_count);
  squared_errors_.resize(vehicle_count);
  obstacle_touching_.assign(vehicle_count, 0);
  metrics_.min_inter_vehicle_distance = kInfinity;
  metrics_.min_obstacle_clearance = kInfinity;
}

RecordMetricsAccumulator::~RecordMetricsAccumulator() = default;
RecordMetricsAccumulator::RecordMetricsAccumulator(RecordMetricsAccumulator&&) noexcept = default;
RecordMetricsAccumulator& RecordMetricsAccumulator::operator=(RecordMetricsAccumulator&&) noexcept = default;

void RecordMetricsAccumulator::reserve(std::size_t samples) {
  metrics_.times.reserve(samples);
  metrics_.formation_error.reserve(samples);
  active_.reserve(samples);
}

void RecordMetricsAccumulator::add(const MetricsSample& sample) {
  const std::size_t index = metrics_.times.size();
  for (std::size_t n = 0; n < vehicle_count_; ++n) {
    const double* row = sample.positions + 3 * n;
    points_[n] = Vector3(row[0], row[1], row[2]);
    const double* velocity = sample.velocities + 3 * n;
    metrics_.max_speed = std::max(metrics_.max_speed, std::sqrt(sum_of_squares(velocity[0], velocity[1], velocity[2])));
  }
  metrics_.times.push_back(sample.time);
  add_separation(index);
  add_clearance(sample);
  add_formation_error(sample);
  active_.push_back(any_positive(sample.detected_obstacles, sample.detected_obstacles_count) ||
                    any_positive(sample.collision_active, sample.collision_active_count));
}

// The contacts from a first range that holds them all, then the smallest separation from ranges
// widened until it is found well inside one.
void RecordMetricsAccumulator::add_separation(std::size_t sample) {
  if (vehicle_count_ < 2) return;
  const double contact_distance = 2.0 * settings_.vehicle_radius;
  double range = std::max(contact_range(settings_), kRangeOverPreviousMinimum * previous_separation_);
  double widest = -1.0;  // the sample's extent times kRangeOverAcceptedMinimum, once needed
  touching_.clear();
  for (bool first_pass = true;; first_pass = false) {
    index_->set_range(range);
    index_->index(points_.data());
    double smallest = kInfinity;
    for (int i = 0; i < static_cast<int>(vehicle_count_); ++i) {
      index_->for_each_within(i, [&](int k) {
        if (k < i) return;
        const double distance = distance_between(points_[i], points_[k]);
        if (distance < smallest) smallest = distance;
        if (first_pass && distance < contact_distance) touching_.emplace_back(i, k);
      });
    }
    if (smallest * kRangeOverAcceptedMinimum < range) {
      previous_separation_ = smallest;
      metrics_.min_inter_vehicle_distance = std::fmin(metrics_.min_inter_vehicle_distance, smallest);
      break;
    }
    if (widest < 0.0) widest = kRangeOverAcceptedMinimum * extent_of(points_);
    if (range > widest) {  // every finite pair was within range
      previous_separation_ = std::isfinite(smallest) ? smallest : 0.0;
      metrics_.min_inter_vehicle_distance = std::fmin(metrics_.min_inter_vehicle_distance, smallest);
      break;
    }
    range *= kRangeGrowth;
  }
  std::sort(touching_.begin(), touching_.end());
  if (!touching_.empty() && !metrics_.first_vehicle_contact.found) {
    metrics_.first_vehicle_contact = FirstContact{true, sample, touching_.front().first, touching_.front().second};
  }
  std::size_t before = 0;
  for (const auto& pair : touching_) {
    while (before < touching_before_.size() && touching_before_[before] < pair) ++before;
    if (before == touching_before_.size() || touching_before_[before] != pair) ++metrics_.vehicle_vehicle_collisions;
  }
  std::swap(touching_, touching_before_);
}

void RecordMetricsAccumulator::add_clearance(const MetricsSample& sample) {
  if (sample.obstacle_clearances == nullptr) return;
  for (std::size_t n = 0; n < vehicle_count_; ++n) {
    const double clearance = sample.obstacle_clearances[n];
    metrics_.min_obstacle_clearance = std::fmin(metrics_.min_obstacle_clearance, clearance);
    const bool touching = clearance < settings_.vehicle_radius;
    if (touching && !metrics_.first_obstacle_contact.found) {
      metrics_.first_obstacle_contact = FirstContact{true, metrics_.times.size() - 1, static_cast<int>(n), 0};
    }
    if (touching && !obstacle_touching_[n]) ++metrics_.vehicle_obstacle_collisions;
    obstacle_touching_[n] = touching ? 1 : 0;
  }
}

// As analysis/metrics.py's formation_error: the mean deviation summed vehicle by vehicle, each
// vehicle's squared error over its axes in order, their mean by numpy's pairwise summation.
void RecordMetricsAccumulator::add_formation_error(const MetricsSample& sample) {
  const double* positions = sample.positions;
  const double* references = sample.reference_positions;
  const double count = static_cast<double>(vehicle_count_);
  double mean[3];
  for (int axis = 0; axis < 3; ++axis) {
    double sum = positions[axis] - references[axis];
    for (std::size_t n = 1; n < vehicle_count_; ++n) sum += positions[3 * n + axis] - references[3 * n + axis];
    mean[axis] = sum / count;
  }
  for (std::size_t n = 0; n < vehicle_count_; ++n) {
    double error[3];
    for (int axis = 0; axis < 3; ++axis)
      error[axis] = (positions[3 * n + axis] - references[3 * n + axis]) - mean[axis];
    squared_errors_[n] = sum_of_squares(error[0], error[1], error[2]);
  }
  metrics_.formation_error.push_back(std::sqrt(numpy_pairwise_sum(squared_errors_.data(), vehicle_count_) / count));
}

// The final error, and as analysis/metrics.py's recovery_time: from the first sample after the last
// one with avoidance, the first run of errors below the threshold that lasts hold_time.
RecordMetrics RecordMetricsAccumulator::finish() const {
  const std::size_t samples = metrics_.times.size();
  if (samples == 0) throw std::invalid_argument("times: empty: expected at least one sample");
  RecordMetrics metrics = metrics_;
  const std::vector<double>& times = metrics.times;
  const std::vector<double>& error = metrics.formation_error;
  std::vector<double> final_errors;
  for (std::size_t sample = 0; sample < samples; ++sample) {
    if (times[sample] >= times[samples - 1] - settings_.final_window) final_errors.push_back(error[sample]);
  }
  metrics.final_formation_error =
      numpy_pairwise_sum(final_errors.data(), final_errors.size()) / static_cast<double>(final_errors.size());

  std::size_t last_active = samples;
  for (std::size_t sample = samples; sample-- > 0;) {
    if (active_[sample]) {
      last_active = sample;
      break;
    }
  }
  metrics.avoided = last_active < samples;
  if (metrics.avoided && last_active + 1 < samples) {
    const std::size_t end_index = last_active + 1;
    const auto below = [&](std::size_t sample) { return error[sample] < settings_.formation_threshold; };
    std::size_t index = end_index;
    while (index < samples && !metrics.recovered) {
      if (!below(index)) {
        ++index;
        continue;
      }
      std::size_t run_end = index;
      while (run_end + 1 < samples && below(run_end + 1)) ++run_end;
      if (times[run_end] - times[index] >= settings_.hold_time - 1e-9) {
        metrics.recovered = true;
        metrics.recovery_time_found = true;
        metrics.recovery_time = times[index] - times[end_index];
      }
      index = run_end + 1;
    }
  }
  metrics.success = metrics.vehicle_vehicle_collisions == 0 && metrics.vehicle_obstacle_collisions == 0 &&
                    metrics.final_formation_error < settings_.formation_threshold &&
                    (!metrics.avoided || metrics.recovered);
  return metrics;
}

void add_record_samples(RecordMetricsAccumulator* accumulator, const RecordMetricsInputs& inputs) {
  const std::size_t rows = 3 * inputs.vehicle_count;
  for (std::size_t t = 0; t < inputs.sample_count; ++t) {
    MetricsSample sample;
    sample.time = inputs.times[t];
    sample.positions = inputs.positions + rows * t;
    sample.velocities = inputs.velocities + rows * t;
    sample.reference_positions = inputs.reference_positions + rows * t;
    if (inputs.obstacle_clearances != nullptr)
      sample.obstacle_clearances = inputs.obstacle_clearances + inputs.vehicle_count * t;
    if (inputs.detected_obstacles != nullptr) {
      sample.detected_obstacles = inputs.detected_obstacles + inputs.detected_obstacles_columns * t;
      sample.detected_obstacles_count = inputs.detected_obstacles_columns;
    }
    if (inputs.collision_active != nullptr) {
      sample.collision_active = inputs.collision_active + inputs.collision_active_columns * t;
      sample.collision_active_count = inputs.collision_active_columns;
    }
    accumulator->add(sample);
  }
}

RecordMetrics record_metrics(const RecordMetricsInputs& inputs) {
  if (inputs.sample_count == 0) throw std::invalid_argument("times: empty: expected at least one sample");
  RecordMetricsAccumulator accumulator(inputs.vehicle_count, inputs.settings);
  accumulator.reserve(inputs.sample_count);
  add_record_samples(&accumulator, inputs);
  return accumulator.finish();
}

}  // namespace pigeon
