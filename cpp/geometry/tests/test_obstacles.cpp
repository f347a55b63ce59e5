// ObstacleField against closed-form geometry: clearance to cylinders (side, caps, edges, inside),
// spheres and boxes (faces, edges, corners, inside), moving obstacles, waypoint paths, validation.
#include <fcl/fcl.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "pigeon/obstacle_field.hpp"
#include "test_support.hpp"

using namespace pigeon;

namespace {

constexpr double kTolerance = 1e-9;

ObstacleDescription cylinder(const Vector3& centre, double radius, double height) {
  ObstacleDescription description;
  description.shape = ObstacleShape::Cylinder;
  description.centre = centre;
  description.radius = radius;
  description.height = height;
  return description;
}

ObstacleDescription sphere(const Vector3& centre, double radius) {
  ObstacleDescription description;
  description.shape = ObstacleShape::Sphere;
  description.centre = centre;
  description.radius = radius;
  return description;
}

ObstacleDescription box(const Vector3& centre, const Vector3& half_extents) {
  ObstacleDescription description;
  description.shape = ObstacleShape::Box;
  description.centre = centre;
  description.half_extents = half_extents;
  return description;
}

bool throws_with(const std::vector<ObstacleDescription>& descriptions, const std::string& expected) {
  try {
    ObstacleField field(descriptions);
  } catch (const std::invalid_argument& error) {
    if (std::string(error.what()).find(expected) == 0) return true;
    std::printf("unexpected message: %s\n", error.what());
  }
  return false;
}

void test_cylinder_clearance() {
  // Centre z is ignored: the cylinder stands on the ground, axis z in [0, 10].
  const ObstacleField field({cylinder(Vector3(2, 3, 77), 1.0, 10.0)});
  CHECK_NEAR(field.centre(0).z(), 5.0, kTolerance);
  CHECK_NEAR(field.clearance(0, Vector3(5, 3, 5)), 2.0, kTolerance);  // side
  CHECK_NEAR(field.clearance(0, Vector3(2 + 3 * std::cos(0.7), 3 + 3 * std::sin(0.7), 9.99)), 2.0, 1e-9);
  CHECK_NEAR(field.clearance(0, Vector3(2.3, 3.2, 12)), 2.0, kTolerance);               // above the top cap
  CHECK_NEAR(field.clearance(0, Vector3(4, 3, 13)), std::hypot(1.0, 3.0), kTolerance);  // beyond the top rim
  CHECK_NEAR(field.clearance(0, Vector3(2, 3, -1.5)), 1.5, kTolerance);                 // below the bottom cap
  CHECK_NEAR(field.clearance(0, Vector3(5, 3, -4)), std::hypot(2.0, 4.0), kTolerance);  // below the rim
  CHECK_NEAR(field.clearance(0, Vector3(3, 3, 5)), 0.0, kTolerance);                    // on the surface
  // Inside: minus the distance to the nearest of barrel, top and bottom.
  CHECK_NEAR(field.clearance(0, Vector3(2.5, 3, 5)), -0.5, kTolerance);
  CHECK_NEAR(field.clearance(0, Vector3(2, 3, 5)), -1.0, kTolerance);
  CHECK_NEAR(field.clearance(0, Vector3(2, 3.1, 9.8)), -0.2, kTolerance);
  CHECK_NEAR(field.clearance(0, Vector3(2.1, 3, 0.3)), -0.3, kTolerance);
  CHECK_NEAR(field.horizontal_radius(0), 1.0, kTolerance);
}

void test_sphere_and_quadrotor_clearance() {
  ObstacleDescription quadrotor = cylinder(Vector3(0, 0, 1.5), 0.25, 3.0);
  quadrotor.is_quadrotor = true;  // a sphere of radius 0.25 whatever the shape says
  const ObstacleField field({sphere(Vector3(1, -2, 3), 2.0), quadrotor});
  const Vector3 centre(1, -2, 3);
  for (const Vector3& offset : {Vector3(3, 0, 0), Vector3(1, 2, -2), Vector3(0.1, 0.2, 0.3), Vector3(0, 0, 0),
                                Vector3(-1.5, 0.5, 0.2), Vector3(0, 0, -2)}) {
    CHECK_NEAR(field.clearance(0, centre + offset), offset.norm() - 2.0, kTolerance);
  }
  CHECK(field.description(1).shape == ObstacleShape::Sphere);
  CHECK_NEAR(field.centre(1).z(), 1.5, kTolerance);  // a quadrotor's z is kept
  CHECK_NEAR(field.clearance(1, Vector3(0, 0, 3.0)), 1.25, kTolerance);
  CHECK_NEAR(field.clearance(1, Vector3(0.1, 0, 1.5)), -0.15, kTolerance);
  CHECK_NEAR(field.horizontal_radius(1), 0.25, kTolerance);
}

void test_box_clearance() {
  const Vector3 c(-1, 2, 4);
  const ObstacleField field({box(c, Vector3(1, 2, 3))});
  CHECK_NEAR(field.clearance(0, c + Vector3(1.5, 0.3, -0.2)), 0.5, kTolerance);   // +x face
  CHECK_NEAR(field.clearance(0, c + Vector3(0.2, -2.7, 1)), 0.7, kTolerance);     // -y face
  CHECK_NEAR(field.clearance(0, c + Vector3(0, 0, 3.25)), 0.25, kTolerance);      // top face
  CHECK_NEAR(field.clearance(0, c + Vector3(1.3, 2.4, 0)), 0.5, kTolerance);      // x-y edge
  CHECK_NEAR(field.clearance(0, c + Vector3(0.5, -2.6, -3.8)), 1.0, kTolerance);  // y-z edge
  CHECK_NEAR(field.clearance(0, c + Vector3(2, 4, 5)), 3.0, kTolerance);          // corner (1, 2, 2)
  CHECK_NEAR(field.clearance(0, c + Vector3(-2, -3, -4)), std::sqrt(3.0), kTolerance);
  CHECK_NEAR(field.clearance(0, c + Vector3(0.8, 0, 0)), -0.2, kTolerance);  // inside, x nearest
  CHECK_NEAR(field.clearance(0, c + Vector3(0, 1.9, 0)), -0.1, kTolerance);
  CHECK_NEAR(field.clearance(0, c + Vector3(0.1, 0.1, -2.6)), -0.4, kTolerance);
  CHECK_NEAR(field.clearance(0, c), -1.0, kTolerance);
  CHECK_NEAR(field.horizontal_radius(0), std::sqrt(5.0), kTolerance);
}

// Outside, clearance() must agree with the generic fcl::distance on the same shapes.
void test_agrees_with_fcl_distance() {
  const ObstacleField field({cylinder(Vector3(0, 0, 0), 1.5, 4.0), sphere(Vector3(1, 1, 1), 0.7),
                             box(Vector3(-2, 1, 3), Vector3(0.5, 1.5, 2.5))});
  const auto cylinder_shape = std::make_shared<fcl::Cylinderd>(1.5, 4.0);
  const auto sphere_shape = std::make_shared<fcl::Sphered>(0.7);
  const auto box_shape = std::make_shared<fcl::Boxd>(1.0, 3.0, 5.0);
  const fcl::CollisionObjectd objects[3] = {
      fcl::CollisionObjectd(cylinder_shape, fcl::Matrix3d::Identity(), fcl::Vector3d(0, 0, 2)),
      fcl::CollisionObjectd(sphere_shape, fcl::Matrix3d::Identity(), fcl::Vector3d(1, 1, 1)),
      fcl::CollisionObjectd(box_shape, fcl::Matrix3d::Identity(), fcl::Vector3d(-2, 1, 3))};
  fcl::CollisionObjectd point(std::make_shared<fcl::Sphered>(0.0));
  std::mt19937_64 generator(7);
  std::uniform_real_distribution<double> coordinate(-6.0, 6.0);
  int compared = 0;
  for (int sample = 0; sample < 3000; ++sample) {
    const Vector3 p(coordinate(generator), coordinate(generator), coordinate(generator) + 2.0);
    point.setTranslation(p);
    for (int k = 0; k < 3; ++k) {
      const double ours = field.clearance(k, p);
      if (ours <= 0.0) continue;
      fcl::DistanceRequestd request;
      fcl::DistanceResultd result;
      CHECK_NEAR(ours, fcl::distance(&point, &objects[k], request, result), 1e-9);
      ++compared;
    }
  }
  CHECK(compared > 6000);
}

void test_minimum_clearance() {
  const ObstacleField field({cylinder(Vector3(0, 0, 0), 1.0, 10.0), sphere(Vector3(10, 0, 2), 1.0)});
  int closest = -7;
  CHECK_NEAR(field.minimum_clearance(Vector3(7, 0, 2), &closest), 2.0, kTolerance);
  CHECK(closest == 1);
  CHECK_NEAR(field.minimum_clearance(Vector3(2, 0, 2), &closest), 1.0, kTolerance);
  CHECK(closest == 0);
  const ObstacleField empty;
  CHECK(empty.count() == 0);
  CHECK(std::isinf(empty.minimum_clearance(Vector3(0, 0, 0), &closest)));
  CHECK(closest == -1);
  CHECK(std::isnan(field.clearance(2, Vector3::Zero())));
  CHECK(std::isnan(field.clearance(-1, Vector3::Zero())));
  CHECK(std::isnan(field.clearance(0, Vector3(std::nan(""), 0, 0))));
  CHECK(std::isnan(field.minimum_clearance(Vector3(0, std::nan(""), 0))));
  CHECK(std::isnan(field.centre(5).x()));
}

// minimum_clearance skips obstacles a cheap bound puts beyond the nearest so far: it must give the
// same bits (and the same index) as the minimum of clearance() over every obstacle, for points
// outside, between, touching and inside cylinders, spheres and boxes packed close together.
void test_minimum_clearance_same_as_every_obstacle() {
  const ObstacleField field({cylinder(Vector3(0, 0, 0), 0.3, 4.0), cylinder(Vector3(0.8, 0.1, 0), 0.4, 2.0),
                             sphere(Vector3(-0.6, 0.5, 1.0), 0.5), box(Vector3(0.2, -0.9, 1.0), Vector3(0.4, 0.3, 1.0)),
                             sphere(Vector3(3.0, 3.0, 2.0), 0.25),
                             box(Vector3(-3.0, 2.0, 0.5), Vector3(1.0, 0.2, 0.5))});
  std::mt19937_64 generator(11);
  std::uniform_real_distribution<double> coordinate(-4.0, 4.0), height(-0.5, 5.0);
  int compared = 0, inside = 0, mismatched = 0;
  for (int sample = 0; sample < 20000; ++sample) {
    const Vector3 point(coordinate(generator), coordinate(generator), height(generator));
    double smallest = std::numeric_limits<double>::infinity();
    int closest = -1;
    for (int k = 0; k < field.count(); ++k) {
      const double distance = field.clearance(k, point);
      if (distance < smallest) {
        smallest = distance;
        closest = k;
      }
    }
    int pruned_closest = -2;
    const double pruned = field.minimum_clearance(point, &pruned_closest);
    if (std::memcmp(&pruned, &smallest, sizeof(double)) != 0 || pruned_closest != closest) ++mismatched;
    inside += smallest < 0.0 ? 1 : 0;
    ++compared;
  }
  std::printf("minimum_clearance: %d points (%d inside an obstacle), %d differ from every obstacle's minimum\n",
              compared, inside, mismatched);
  CHECK(inside > 100);
  CHECK(mismatched == 0);
}

// Of equal clearances the lowest index is the closest, as in asking every obstacle in order, also
// when the obstacle of the least bound (asked first) has the higher index: the point is 1 m from a
// cylinder (index 0, its bound 1 m) and 1 m from a sphere above its level (index 1, bound 0.5 m).
void test_minimum_clearance_tie_keeps_lowest_index() {
  const ObstacleField field({cylinder(Vector3(2.75, 0, 0), 0.25, 8.0), sphere(Vector3(0.75, 0, 3.0), 0.25)});
  const Vector3 point(1.5, 0, 2.0);
  const double from_cylinder = field.clearance(0, point), from_sphere = field.clearance(1, point);
  std::printf("tie: cylinder %.17g m, sphere %.17g m\n", from_cylinder, from_sphere);
  CHECK(from_cylinder == 1.0 && from_sphere == 1.0);
  int closest = -1;
  CHECK(field.minimum_clearance(point, &closest) == 1.0);
  CHECK(closest == 0);
}

void test_constant_velocity() {
  ObstacleDescription moving = sphere(Vector3(1, 2, 3), 0.5);
  moving.motion = ObstacleMotionKind::ConstantVelocity;
  moving.velocity = Vector3(1, -1, 0.5);
  moving.start_time = 2.0;
  ObstacleDescription post = cylinder(Vector3(0, 0, 0), 1.0, 6.0);
  post.motion = ObstacleMotionKind::ConstantVelocity;
  post.velocity = Vector3(0, 2, 1);  // the vertical part is dropped: it stays on the ground
  ObstacleField field({moving, post});
  CHECK((field.centre(0) - Vector3(1, 2, 3)).norm() < kTolerance);
  CHECK(field.velocity(0).norm() == 0.0);
  field.update(2.0);
  CHECK((field.centre(0) - Vector3(1, 2, 3)).norm() < kTolerance);
  CHECK((field.velocity(0) - Vector3(1, -1, 0.5)).norm() < kTolerance);
  field.update(5.0);
  CHECK((field.centre(0) - Vector3(4, -1, 4.5)).norm() < kTolerance);
  CHECK_NEAR(field.clearance(0, Vector3(4, -1, 7.5)), 2.5, kTolerance);
  CHECK((field.centre(1) - Vector3(0, 10, 3)).norm() < kTolerance);
  CHECK((field.velocity(1) - Vector3(0, 2, 0)).norm() < kTolerance);
  CHECK_NEAR(field.clearance(1, Vector3(0, 12, 3)), 1.0, kTolerance);
  CHECK_NEAR(field.clearance(1, Vector3(0, 10, 7)), 1.0, kTolerance);
  field.update(1.0);  // back in time: before the start again
  CHECK((field.centre(0) - Vector3(1, 2, 3)).norm() < kTolerance);
  CHECK(field.velocity(0).norm() == 0.0);
  field.update(std::nan(""));  // ignored
  CHECK((field.centre(0) - Vector3(1, 2, 3)).norm() < kTolerance);
}

void test_waypoints() {
  ObstacleDescription path = sphere(Vector3(50, 50, 50), 0.3);  // centre unused for waypoints
  path.motion = ObstacleMotionKind::Waypoints;
  path.waypoints = {Vector3(0, 0, 1), Vector3(3, 0, 1), Vector3(3, 4, 1)};
  path.waypoint_speed = 1.0;
  path.start_time = 1.0;
  ObstacleDescription loop = path;
  loop.waypoint_loop = true;
  ObstacleDescription repeated = path;
  repeated.waypoints = {Vector3(0, 0, 0), Vector3(0, 0, 0), Vector3(2, 0, 0)};
  repeated.waypoint_speed = 2.0;
  repeated.start_time = 0.0;
  ObstacleField field({path, loop, repeated});
  const auto at = [&field](int index, double time, const Vector3& centre, const Vector3& velocity) {
    field.update(time);
    const bool ok = (field.centre(index) - centre).norm() < 1e-9 && (field.velocity(index) - velocity).norm() < 1e-9;
    if (!ok) {
      std::printf("obstacle %d at t=%g: centre (%g, %g, %g) velocity (%g, %g, %g)\n", index, time,
                  field.centre(index).x(), field.centre(index).y(), field.centre(index).z(), field.velocity(index).x(),
                  field.velocity(index).y(), field.velocity(index).z());
    }
    return ok;
  };
  CHECK(at(0, 0.0, Vector3(0, 0, 1), Vector3::Zero()));
  CHECK(at(0, 1.0, Vector3(0, 0, 1), Vector3(1, 0, 0)));
  CHECK(at(0, 2.5, Vector3(1.5, 0, 1), Vector3(1, 0, 0)));
  CHECK(at(0, 5.0, Vector3(3, 1, 1), Vector3(0, 1, 0)));
  CHECK(at(0, 7.9, Vector3(3, 3.9, 1), Vector3(0, 1, 0)));
  CHECK(at(0, 8.0, Vector3(3, 4, 1), Vector3::Zero()));  // stops at the last waypoint
  CHECK(at(0, 100.0, Vector3(3, 4, 1), Vector3::Zero()));
  // The loop closes with the segment back to the first waypoint: 3 + 4 + 5 = 12 m per lap.
  CHECK(at(1, 1.0 + 7.0 + 2.5, Vector3(1.5, 2, 1), Vector3(-0.6, -0.8, 0)));
  CHECK(at(1, 1.0 + 12.0 + 1.5, Vector3(1.5, 0, 1), Vector3(1, 0, 0)));
  CHECK(at(1, 1.0 + 36.0 + 5.0, Vector3(3, 2, 1), Vector3(0, 1, 0)));
  CHECK(at(2, 0.5, Vector3(1, 0, 0), Vector3(2, 0, 0)));  // a repeated waypoint is skipped
  CHECK(at(2, 1.5, Vector3(2, 0, 0), Vector3::Zero()));
  field.update(2.5);
  CHECK_NEAR(field.clearance(0, Vector3(1.5, 0, 3)), 1.7, kTolerance);
}

void test_cylinder_on_waypoints_stays_on_the_ground() {
  ObstacleDescription post = cylinder(Vector3(0, 0, 0), 0.5, 4.0);
  post.motion = ObstacleMotionKind::Waypoints;
  post.waypoints = {Vector3(0, 0, 0), Vector3(0, 0, 3), Vector3(4, 0, 9)};  // horizontal path: 4 m
  post.waypoint_speed = 2.0;
  ObstacleField field({post});
  field.update(1.0);
  CHECK((field.centre(0) - Vector3(2, 0, 2)).norm() < 1e-9);
  CHECK((field.velocity(0) - Vector3(2, 0, 0)).norm() < 1e-9);
}

void test_law_inputs() {
  ObstacleDescription moving = box(Vector3(4, 5, 6), Vector3(3, 4, 1));
  moving.motion = ObstacleMotionKind::ConstantVelocity;
  moving.velocity = Vector3(0, -1, 0);
  ObstacleField field({cylinder(Vector3(1, 2, 0), 0.75, 3.0), moving});
  field.update(2.0);
  ObstacleInput inputs[2];
  field.fill_law_inputs(inputs);
  CHECK(inputs[0].id == 0 && inputs[1].id == 1);
  CHECK((inputs[0].centre - Vector3(1, 2, 1.5)).norm() < kTolerance);
  CHECK_NEAR(inputs[0].radius, 0.75, kTolerance);
  CHECK((inputs[1].centre - Vector3(4, 3, 6)).norm() < kTolerance);
  CHECK((inputs[1].velocity - Vector3(0, -1, 0)).norm() < kTolerance);
  CHECK_NEAR(inputs[1].radius, 5.0, kTolerance);
}

void test_validation() {
  ObstacleDescription bad_radius = cylinder(Vector3::Zero(), -1.0, 5.0);
  CHECK(validate(bad_radius) == "radius: -1: expected a positive number (m)");
  CHECK(validate(cylinder(Vector3::Zero(), 1.0, 0.0)) == "height: 0: expected a positive number (m)");
  CHECK(validate(sphere(Vector3::Zero(), std::numeric_limits<double>::infinity())) ==
        "radius: inf: expected a positive number (m)");
  CHECK(validate(box(Vector3::Zero(), Vector3(1, -2, 3))) ==
        "half_extents: [1, -2, 3]: expected three positive numbers (m)");
  CHECK(validate(sphere(Vector3(0, std::nan(""), 0), 1.0))
            .find("centre: [0, nan, 0]: expected three finite numbers (m)") == 0);
  ObstacleDescription sphere_with_bad_height = sphere(Vector3::Zero(), 1.0);
  sphere_with_bad_height.height = -3.0;  // unused by a sphere, but no height is ever negative
  CHECK(validate(sphere_with_bad_height) == "height: -3: expected a positive number (m)");
  ObstacleDescription path = sphere(Vector3::Zero(), 1.0);
  path.motion = ObstacleMotionKind::Waypoints;
  path.waypoints = {Vector3(1, 2, 3)};
  CHECK(validate(path) == "waypoints: 1 point(s): expected at least two for waypoints motion");
  path.waypoints.push_back(Vector3(std::nan(""), 0, 0));
  CHECK(validate(path).find("waypoints[1]: [nan, 0, 0]: expected three finite numbers (m)") == 0);
  path.waypoints[1] = Vector3(2, 2, 2);
  path.waypoint_speed = 0.0;
  CHECK(validate(path) == "waypoint_speed: 0: expected a positive number (m/s)");
  path.waypoint_speed = 1.0;
  CHECK(validate(path).empty());
  ObstacleDescription moving = sphere(Vector3::Zero(), 1.0);
  moving.motion = ObstacleMotionKind::ConstantVelocity;
  moving.velocity = Vector3(std::numeric_limits<double>::infinity(), 0, 0);
  CHECK(validate(moving).find("velocity: [inf, 0, 0]: expected three finite numbers (m/s)") == 0);
  moving.velocity = Vector3::Zero();
  moving.start_time = std::nan("");
  CHECK(validate(moving) == "start_time: nan: expected a number >= 0 (s)");
  CHECK(throws_with({sphere(Vector3::Zero(), 1.0), bad_radius}, "obstacles[1].radius: -1"));
  CHECK(throws_with(std::vector<ObstacleDescription>(kMaxTrackedObstacles + 1, sphere(Vector3::Zero(), 1.0)),
                    "obstacles: 257 obstacles: expected at most 256"));
  bool out_of_range = false;
  try {
    ObstacleField({sphere(Vector3::Zero(), 1.0)}).description(1);
  } catch (const std::out_of_range&) {
    out_of_range = true;
  }
  CHECK(out_of_range);
}

void test_move() {
  ObstacleField field({sphere(Vector3(1, 0, 0), 1.0)});
  ObstacleField moved(std::move(field));
  CHECK(moved.count() == 1);
  CHECK_NEAR(moved.clearance(0, Vector3(4, 0, 0)), 2.0, kTolerance);
  field = std::move(moved);
  CHECK(field.count() == 1);
}

}  // namespace

int main() {
  test_cylinder_clearance();
  test_sphere_and_quadrotor_clearance();
  test_box_clearance();
  test_agrees_with_fcl_distance();
  test_minimum_clearance();
  test_minimum_clearance_same_as_every_obstacle();
  test_minimum_clearance_tie_keeps_lowest_index();
  test_constant_velocity();
  test_waypoints();
  test_cylinder_on_waypoints_stays_on_the_ground();
  test_law_inputs();
  test_validation();
  test_move();
  return pigeon_test::test_exit_code();
}
