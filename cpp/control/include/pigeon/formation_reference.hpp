// The desired formation c(t) that every vehicle knows: per-vehicle offsets about a centre that
// holds still until a start time and then moves at constant velocity, optionally rotating about
// the vertical through the centre (the paper's time-varying circle).
#pragma once

#include <string>
#include <vector>

#include "pigeon/math_types.hpp"

namespace pigeon {

struct FormationDescription {
  std::vector<Vector3> offsets;               // m, one per vehicle, at time 0
  Vector3 centre_start = Vector3::Zero();     // m
  Vector3 centre_velocity = Vector3::Zero();  // m/s, once moving
  double centre_start_time = 0.0;             // s
  double rotation_rate = 0.0;                 // rad/s about +z
};

std::string validate(const FormationDescription& description);

class FormationReference {
 public:
  FormationReference() = default;
  explicit FormationReference(const FormationDescription& description);

  int vehicle_count() const { return static_cast<int>(description_.offsets.size()); }
  // c_i(t): desired position and velocity of vehicle i.
  KinematicState reference(int vehicle, double time) const noexcept;
  // d/dt vc_i(t).
  Vector3 reference_acceleration(int vehicle, double time) const noexcept;
  Vector3 centre(double time) const noexcept;
  Vector3 centre_velocity(double time) const noexcept;
  const FormationDescription& description() const { return description_; }

 private:
  Vector3 rotated_offset(int vehicle, double time) const noexcept;
  FormationDescription description_;
};

}  // namespace pigeon
