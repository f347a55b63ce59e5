// The runtime processes' configuration: the JSON file the Python launcher writes from a Scenario
// (python/pigeonlcm/runtime/config.py), with exactly the field names of SimulationConfig and the
// structs inside it. Absent fields keep their C++ defaults; unknown fields, wrong types and values
// that validate(SimulationConfig) rejects are errors naming the field. JSON has no infinity:
// network.range may be null for "unlimited".
#pragma once

#include <string>

#include "pigeon/simulation_config.hpp"

namespace pigeon {

// The runtime's message arrays are fixed at this many vehicles and obstacles.
constexpr int kRuntimeMaxVehicles = 64;
constexpr int kRuntimeMaxObstacles = 64;

// Throws std::invalid_argument "field: value: expected ..." (fields as JSON paths, e.g.
// "obstacles[1].shape" or "law.k1p"), or "config: ..." for text that is not JSON.
SimulationConfig simulation_config_from_json(const std::string& json_text);
// Reads the file; errors as above, prefixed with the path.
SimulationConfig load_simulation_config_file(const std::string& path);
// Every field, in the same format (round-trips through simulation_config_from_json).
std::string simulation_config_to_json(const SimulationConfig& config);

// validate(config) plus the runtime's own limits (at most kRuntimeMaxVehicles vehicles and
// kRuntimeMaxObstacles obstacles); empty when valid.
std::string validate_runtime_config(const SimulationConfig& config);

}  // namespace pigeon
