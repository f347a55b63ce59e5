// LawInputs from Python arguments, for every binding of a controller in the law's slot. The
// vectors must outlive the returned view.
#pragma once

#include <vector>

#include "numpy_conversion.hpp"
#include "pigeon/formation_avoidance_law.hpp"

namespace pigeon::bindings {

inline LawInputs law_inputs(const KinematicState& own, const KinematicState& own_reference,
                            const std::vector<NeighbourInput>& neighbours, const std::vector<ObstacleInput>& obstacles,
                            const py::handle& reference_acceleration) {
  LawInputs inputs;
  inputs.own = own;
  inputs.own_reference = own_reference;
  inputs.reference_acceleration = reference_acceleration.is_none()
                                      ? Vector3::Zero()
                                      : vector3_from_python(reference_acceleration, "reference_acceleration");
  inputs.neighbours = neighbours.data();
  inputs.neighbour_count = static_cast<int>(neighbours.size());
  inputs.obstacles = obstacles.data();
  inputs.obstacle_count = static_cast<int>(obstacles.size());
  return inputs;
}

}  // namespace pigeon::bindings
