// record_metrics(): the metrics of a record (cpp/sim record_metrics.hpp) from numpy arrays, the
// GIL released while they are computed. The shapes are checked here; a wrong one raises ValueError
// naming the argument.
#include <pybind11/stl.h>

#include <optional>
#include <string>

#include "metrics_conversion.hpp"
#include "numpy_conversion.hpp"
#include "pigeon/record_metrics.hpp"
#include "register_bindings.hpp"

namespace pigeon::bindings {
namespace {

using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;
using IntArray = py::array_t<int, py::array::c_style | py::array::forcecast>;

py::dict contact_to_dict(const FirstContact& contact) {
  py::dict result;
  result["sample"] = contact.sample;
  result["vehicle"] = contact.vehicle;
  result["other"] = contact.other;
  return result;
}

std::string shape_of(const py::array& array) { return std::string(py::str(array.attr("shape"))); }

void check_size(const py::array& array, const char* name, std::size_t expected, const std::string& what) {
  if (static_cast<std::size_t>(array.size()) != expected) {
    throw py::value_error(std::string(name) + ": shape " + shape_of(array) + ": expected " + what);
  }
}

}  // namespace

py::dict metrics_to_dict(const RecordMetrics& metrics) {
  py::dict result;
  result["min_inter_vehicle_distance_m"] = metrics.min_inter_vehicle_distance;
  result["min_obstacle_clearance_m"] = metrics.min_obstacle_clearance;
  result["vehicle_vehicle_collisions"] = metrics.vehicle_vehicle_collisions;
  result["vehicle_obstacle_collisions"] = metrics.vehicle_obstacle_collisions;
  py::array_t<double> error(static_cast<py::ssize_t>(metrics.formation_error.size()));
  std::copy(metrics.formation_error.begin(), metrics.formation_error.end(), error.mutable_data());
  result["formation_error_m"] = error;
  py::array_t<double> times(static_cast<py::ssize_t>(metrics.times.size()));
  std::copy(metrics.times.begin(), metrics.times.end(), times.mutable_data());
  result["times_s"] = times;
  result["final_formation_error_m"] = metrics.final_formation_error;
  result["avoided"] = metrics.avoided;
  result["recovered"] = metrics.recovered;
  result["recovery_time_s"] = metrics.recovery_time_found ? py::cast(metrics.recovery_time) : py::none();
  result["max_speed_mps"] = metrics.max_speed;
  result["success"] = metrics.success;
  result["first_vehicle_contact"] =
      metrics.first_vehicle_contact.found ? py::object(contact_to_dict(metrics.first_vehicle_contact)) : py::none();
  result["first_obstacle_contact"] =
      metrics.first_obstacle_contact.found ? py::object(contact_to_dict(metrics.first_obstacle_contact)) : py::none();
  return result;
}

namespace {

// The arrays' views as RecordMetricsInputs (they must outlive it); ValueError naming a bad shape.
RecordMetricsInputs inputs_from_python(const DoubleArray& times, const DoubleArray& positions,
                                       const DoubleArray& velocities, const DoubleArray& reference_positions,
                                       const std::optional<DoubleArray>& obstacle_clearances,
                                       const std::optional<IntArray>& detected_obstacles,
                                       const std::optional<IntArray>& collision_active) {
  RecordMetricsInputs inputs;
  inputs.sample_count = static_cast<std::size_t>(times.size());
  if (times.ndim() != 1) throw py::value_error("times: shape " + shape_of(times) + ": expected (T,)");
  if (positions.ndim() != 3 || static_cast<std::size_t>(positions.shape(0)) != inputs.sample_count ||
      positions.shape(2) != 3) {
    throw py::value_error("positions: shape " + shape_of(positions) +
                          ": expected (T, N, 3) with T = " + std::to_string(inputs.sample_count));
  }
  inputs.vehicle_count = static_cast<std::size_t>(positions.shape(1));
  const std::size_t rows = inputs.sample_count * inputs.vehicle_count;
  check_size(velocities, "velocities", 3 * rows, "(T, N, 3) like positions");
  check_size(reference_positions, "reference_positions", 3 * rows, "(T, N, 3) like positions");
  inputs.times = times.data();
  inputs.positions = positions.data();
  inputs.velocities = velocities.data();
  inputs.reference_positions = reference_positions.data();
  if (obstacle_clearances && obstacle_clearances->size() > 0) {
    check_size(*obstacle_clearances, "obstacle_clearances", rows, "(T, N)");
    inputs.obstacle_clearances = obstacle_clearances->data();
  }
  const auto telemetry = [&](const std::optional<IntArray>& array, const char* name, const int** values,
                             std::size_t* columns) {
    if (!array || array->size() == 0 || inputs.sample_count == 0) return;
    if (static_cast<std::size_t>(array->size()) % inputs.sample_count != 0) {
      check_size(*array, name, 0, "(T, M) with T = " + std::to_string(inputs.sample_count));
    }
    *values = array->data();
    *columns = static_cast<std::size_t>(array->size()) / inputs.sample_count;
  };
  telemetry(detected_obstacles, "detected_obstacles", &inputs.detected_obstacles, &inputs.detected_obstacles_columns);
  telemetry(collision_active, "collision_active", &inputs.collision_active, &inputs.collision_active_columns);
  return inputs;
}

MetricsSettings settings_of(double vehicle_radius, double formation_threshold, double hold_time, double final_window) {
  return MetricsSettings{vehicle_radius, formation_threshold, hold_time, final_window};
}

py::dict record_metrics_from_python(const DoubleArray& times, const DoubleArray& positions,
                                    const DoubleArray& velocities, const DoubleArray& reference_positions,
                                    const std::optional<DoubleArray>& obstacle_clearances,
                                    const std::optional<IntArray>& detected_obstacles,
                                    const std::optional<IntArray>& collision_active, double vehicle_radius,
                                    double formation_threshold, double hold_time, double final_window) {
  RecordMetricsInputs inputs = inputs_from_python(times, positions, velocities, reference_positions,
                                                  obstacle_clearances, detected_obstacles, collision_active);
  inputs.settings = settings_of(vehicle_radius, formation_threshold, hold_time, final_window);
  RecordMetrics metrics;
  {
    py::gil_scoped_release release;
    metrics = record_metrics(inputs);  // std::invalid_argument becomes ValueError
  }
  return metrics_to_dict(metrics);
}

// A record's metrics fed block by block (a log read in one pass): add() takes arrays shaped as
// record_metrics' of the vehicle count given at construction.
class MetricsAccumulatorBinding {
 public:
  MetricsAccumulatorBinding(std::size_t vehicle_count, double vehicle_radius, double formation_threshold,
                            double hold_time, double final_window)
      : vehicle_count_(vehicle_count),
        accumulator_(vehicle_count, settings_of(vehicle_radius, formation_threshold, hold_time, final_window)) {}

  void add(const DoubleArray& times, const DoubleArray& positions, const DoubleArray& velocities,
           const DoubleArray& reference_positions, const std::optional<DoubleArray>& obstacle_clearances,
           const std::optional<IntArray>& detected_obstacles, const std::optional<IntArray>& collision_active) {
    const RecordMetricsInputs inputs = inputs_from_python(times, positions, velocities, reference_positions,
                                                          obstacle_clearances, detected_obstacles, collision_active);
    if (inputs.sample_count == 0) return;
    if (inputs.vehicle_count != vehicle_count_) {
      throw py::value_error("positions: shape " + shape_of(positions) + ": expected (T, " +
                            std::to_string(vehicle_count_) + ", 3) for this accumulator");
    }
    py::gil_scoped_release release;
    add_record_samples(&accumulator_, inputs);
  }

  std::size_t sample_count() const { return accumulator_.sample_count(); }
  py::dict finish() const { return metrics_to_dict(accumulator_.finish()); }

 private:
  std::size_t vehicle_count_;
  RecordMetricsAccumulator accumulator_;
};

}  // namespace

void register_metrics(py::module_& module) {
  module.def("record_metrics", &record_metrics_from_python, py::arg("times"), py::arg("positions"),
             py::arg("velocities"), py::arg("reference_positions"), py::arg("obstacle_clearances") = py::none(),
             py::arg("detected_obstacles") = py::none(), py::arg("collision_active") = py::none(),
             py::arg("vehicle_radius") = 0.25, py::arg("formation_threshold") = 0.2, py::arg("hold_time") = 1.0,
             py::arg("final_window") = 1.0,
             "The metrics of a record (times (T,) s; positions, velocities, reference_positions (T, N, 3); "
             "obstacle_clearances (T, N) m or None; the law's telemetry (T, M) or None), pairs found through a "
             "range index: a dict of min_inter_vehicle_distance_m, min_obstacle_clearance_m, "
             "vehicle_vehicle_collisions, vehicle_obstacle_collisions, formation_error_m (T,), "
             "final_formation_error_m, avoided, recovered, recovery_time_s (None if not recovered), max_speed_mps, "
             "success, first_vehicle_contact and first_obstacle_contact ({sample, vehicle, other} or None).");
  py::class_<MetricsAccumulatorBinding>(module, "MetricsAccumulator",
                                        "record_metrics() of a record fed block by block, in time order: its "
                                        "memory is O(N) plus two numbers per sample.")
      .def(py::init<std::size_t, double, double, double, double>(), py::arg("vehicle_count"),
           py::arg("vehicle_radius") = 0.25, py::arg("formation_threshold") = 0.2, py::arg("hold_time") = 1.0,
           py::arg("final_window") = 1.0)
      .def("add", &MetricsAccumulatorBinding::add, py::arg("times"), py::arg("positions"), py::arg("velocities"),
           py::arg("reference_positions"), py::arg("obstacle_clearances") = py::none(),
           py::arg("detected_obstacles") = py::none(), py::arg("collision_active") = py::none(),
           "Adds a block of samples shaped as record_metrics' arguments (after those added before).")
      .def_property_readonly("sample_count", &MetricsAccumulatorBinding::sample_count, "The samples added so far.")
      .def("finish", &MetricsAccumulatorBinding::finish,
           "record_metrics()'s dict of every sample added; ValueError when none was.");
}

}  // namespace pigeon::bindings
