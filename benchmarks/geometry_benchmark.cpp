// Nanoseconds per ObstacleField call: clearance of a point to each shape (DESIGN budget: FCL
// sphere-cylinder distance about 0.13 us), inside a cylinder (FCL contact query), the generic
// fcl::distance for comparison, and update / minimum_clearance over a 10-obstacle field.
// Prints one line of JSON per measurement.
#include <fcl/fcl.h>

#include <cstdio>
#include <vector>

#include "benchmark_timing.hpp"
#include "pigeon/obstacle_field.hpp"

using namespace pigeon;

namespace {

void report(const char* name, const pigeon_benchmark::Timing& timing, double checksum) {
  std::printf(
      "{\"benchmark\": \"geometry\", \"case\": \"%s\", \"median_ns\": %.1f, \"best_ns\": %.1f, "
      "\"checksum\": %.6g}\n",
      name, timing.median_ns, timing.best_ns, checksum);
}

ObstacleDescription shaped(ObstacleShape shape, const Vector3& centre) {
  ObstacleDescription description;
  description.shape = shape;
  description.centre = centre;
  description.radius = 0.5;
  description.height = 10.0;
  description.half_extents = Vector3(0.5, 1.0, 2.0);
  return description;
}

}  // namespace

int main() {
  const ObstacleField field({shaped(ObstacleShape::Cylinder, Vector3(0, 0, 0)),
                             shaped(ObstacleShape::Sphere, Vector3(0, 0, 2)),
                             shaped(ObstacleShape::Box, Vector3(0, 0, 2))});
  const char* names[3] = {"clearance_cylinder", "clearance_sphere", "clearance_box"};
  const int rounds = 21;
  const int calls = 200000;
  for (int k = 0; k < 3; ++k) {
    double checksum = 0.0;
    const auto timing = pigeon_benchmark::nanoseconds_per_call(
        rounds, calls, [&](int call) { checksum += field.clearance(k, Vector3(2.0 + 1e-6 * call, 1.0, 2.0)); });
    report(names[k], timing, checksum);
  }
  {
    double checksum = 0.0;
    const auto timing = pigeon_benchmark::nanoseconds_per_call(
        rounds, calls / 10, [&](int call) { checksum += field.clearance(0, Vector3(0.1 + 1e-7 * call, 0.0, 2.0)); });
    report("clearance_inside_cylinder", timing, checksum);
  }
  {
    // What the same query costs through the generic fcl::distance (object types, dispatch table).
    const auto cylinder = std::make_shared<fcl::Cylinderd>(0.5, 10.0);
    const fcl::CollisionObjectd obstacle(cylinder, fcl::Matrix3d::Identity(), fcl::Vector3d(0, 0, 5));
    fcl::CollisionObjectd point(std::make_shared<fcl::Sphered>(0.0));
    double checksum = 0.0;
    const auto timing = pigeon_benchmark::nanoseconds_per_call(rounds, calls, [&](int call) {
      point.setTranslation(fcl::Vector3d(2.0 + 1e-6 * call, 1.0, 2.0));
      fcl::DistanceRequestd request;
      fcl::DistanceResultd result;
      checksum += fcl::distance(&point, &obstacle, request, result);
    });
    report("fcl_distance_cylinder", timing, checksum);
  }
  std::vector<ObstacleDescription> ten;
  for (int k = 0; k < 10; ++k) {
    ObstacleDescription description =
        shaped(k % 2 == 0 ? ObstacleShape::Cylinder : ObstacleShape::Sphere, Vector3(5.0 * k, 2.0 * (k % 3), 1.5));
    if (k % 3 == 0) {
      description.motion = ObstacleMotionKind::Waypoints;
      description.waypoints = {Vector3(5.0 * k, 0, 1.5), Vector3(5.0 * k, 10, 1.5), Vector3(5.0 * k + 3, 10, 1.5)};
      description.waypoint_loop = true;
    } else if (k % 3 == 1) {
      description.motion = ObstacleMotionKind::ConstantVelocity;
      description.velocity = Vector3(0.0, -1.0, 0.0);
    }
    ten.push_back(description);
  }
  ObstacleField field_of_ten(ten);
  {
    double checksum = 0.0;
    const auto timing = pigeon_benchmark::nanoseconds_per_call(rounds, calls / 10, [&](int call) {
      field_of_ten.update(1e-3 * call);
      checksum += field_of_ten.centre(3).y();
    });
    report("update_10_obstacles", timing, checksum);
  }
  {
    double checksum = 0.0;
    const auto timing = pigeon_benchmark::nanoseconds_per_call(rounds, calls / 10, [&](int call) {
      int closest = -1;
      checksum += field_of_ten.minimum_clearance(Vector3(12.0 + 1e-5 * call, 3.0, 1.0), &closest) + closest;
    });
    report("minimum_clearance_10_obstacles", timing, checksum);
  }
  return 0;
}
