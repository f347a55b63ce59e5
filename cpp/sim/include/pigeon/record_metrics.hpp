// The metrics of a run (docs/metrics.md): separation, obstacle clearance, the episodes of contact,
// formation error, recovery after avoidance, top speed, sample by sample as the run goes
// (RecordMetricsAccumulator) or from a whole record (record_metrics). Pairs of vehicles are found
// through a RangeIndex, so a pair farther apart than the largest distance of interest is never
// visited: O(N) per sample for a swarm whose vehicles keep some spacing.
// python/pigeonlcm/analysis/metrics.py is the reference it is tested against; every sum runs in
// the order numpy's runs it there (the same bits).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include "pigeon/math_types.hpp"

namespace pigeon {

class RangeIndex;

// The thresholds of the metrics (analysis/metrics.py's defaults).
struct MetricsSettings {
  double vehicle_radius =
      0.25;  // m; two centres closer than twice it, or a centre closer than it to a surface: contact
  double formation_threshold = 0.2;  // m, RMS shape error "in formation"
  double hold_time = 1.0;            // s, the error must stay below the threshold this long to recover
  double final_window = 1.0;         // s, the final error's averaging stretch
};

// One sample of every vehicle, arrays of N rows (positions etc. N x 3, row-major).
struct MetricsSample {
  double time = 0.0;                            // s
  const double* positions = nullptr;            // m, ground truth
  const double* velocities = nullptr;           // m/s, ground truth
  const double* reference_positions = nullptr;  // m, c_i(t)
  const double* obstacle_clearances = nullptr;  // m, to the nearest obstacle surface; null: no obstacles
  // The law's telemetry of the sample (any length; some entry > 0: avoidance is active).
  const int* detected_obstacles = nullptr;
  std::size_t detected_obstacles_count = 0;
  const int* collision_active = nullptr;
  std::size_t collision_active_count = 0;
};

// The first sample with a contact; for two vehicles the pair (vehicle < other) smallest in
// lexicographic order among those touching then.
struct FirstContact {
  bool found = false;
  std::size_t sample = 0;
  int vehicle = 0;
  int other = 0;  // the second vehicle (vehicle-vehicle), unused for an obstacle
};

struct RecordMetrics {
  double min_inter_vehicle_distance = 0.0;  // m, +inf with fewer than two vehicles
  double min_obstacle_clearance = 0.0;      // m, +inf without obstacles
  std::int64_t vehicle_vehicle_collisions = 0;
  std::int64_t vehicle_obstacle_collisions = 0;
  std::vector<double> times;            // T, s: the samples the metrics were computed at
  std::vector<double> formation_error;  // T, m: RMS shape error (Definition 1)
  double final_formation_error = 0.0;   // m
  bool avoided = false;                 // some avoidance happened (recovery then applies)
  bool recovered = false;
  bool recovery_time_found = false;
  double recovery_time = 0.0;  // s after avoidance ended, when recovery_time_found
  double max_speed = 0.0;      // m/s
  bool success = false;
  FirstContact first_vehicle_contact;
  FirstContact first_obstacle_contact;
};

// The metrics of a run fed one sample at a time; its memory is O(N) plus a few numbers per sample.
class RecordMetricsAccumulator {
 public:
  // Throws std::invalid_argument for no vehicles or a vehicle radius not finite and >= 0.
  RecordMetricsAccumulator(std::size_t vehicle_count, const MetricsSettings& settings);
  ~RecordMetricsAccumulator();
  RecordMetricsAccumulator(RecordMetricsAccumulator&&) noexcept;
  RecordMetricsAccumulator& operator=(RecordMetricsAccumulator&&) noexcept;

  void reserve(std::size_t samples);
  void add(const MetricsSample& sample);
  std::size_t sample_count() const { return metrics_.times.size(); }
  const FirstContact& first_obstacle_contact() const { return metrics_.first_obstacle_contact; }
  // Which obstacle the first obstacle contact was with (the accumulator sees clearances only).
  void set_first_obstacle_contact_other(int obstacle) { metrics_.first_obstacle_contact.other = obstacle; }
  // Throws std::invalid_argument when no sample was added.
  RecordMetrics finish() const;

 private:
  void add_separation(std::size_t sample);
  void add_clearance(const MetricsSample& sample);
  void add_formation_error(const MetricsSample& sample);

  std::size_t vehicle_count_;
  MetricsSettings settings_;
  std::unique_ptr<RangeIndex> index_;
  std::vector<Vector3> points_;
  std::vector<double> squared_errors_;
  std::vector<unsigned char> obstacle_touching_;  // per vehicle at the previous sample
  std::vector<std::pair<int, int>> touching_, touching_before_;
  double previous_separation_;
  RecordMetrics metrics_;
  std::vector<unsigned char> active_;  // per sample: avoidance active
};

// Views of a record, row-major: sample_count samples of vehicle_count vehicles.
struct RecordMetricsInputs {
  std::size_t sample_count = 0;
  std::size_t vehicle_count = 0;
  const double* times = nullptr;                // T, s
  const double* positions = nullptr;            // T x N x 3, m
  const double* velocities = nullptr;           // T x N x 3, m/s
  const double* reference_positions = nullptr;  // T x N x 3, m
  const double* obstacle_clearances = nullptr;  // T x N, m; null: no obstacles
  const int* detected_obstacles = nullptr;      // T x M law telemetry (M: its columns), or null
  std::size_t detected_obstacles_columns = 0;
  const int* collision_active = nullptr;  // T x M law telemetry, or null
  std::size_t collision_active_columns = 0;
  MetricsSettings settings;
};

// The accumulator fed every sample of the record. Throws std::invalid_argument for an empty record.
RecordMetrics record_metrics(const RecordMetricsInputs& inputs);
// Feeds every sample of inputs to an accumulator of inputs.vehicle_count vehicles (a record read
// block by block; inputs.settings are the accumulator's own).
void add_record_samples(RecordMetricsAccumulator* accumulator, const RecordMetricsInputs& inputs);

// numpy's pairwise sum (its add.reduce over a contiguous row), for the same bits as the reference.
double numpy_pairwise_sum(const double* values, std::size_t count) noexcept;

}  // namespace pigeon
