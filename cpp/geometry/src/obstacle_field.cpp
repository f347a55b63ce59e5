// Obstacle geometry and motion: FCL shapes posed by a time-parametrised motion, clearance of a
// point to their surface through FCL's narrow phase, and the law's view of them.
#include "pigeon/obstacle_field.hpp"

#include <fcl/fcl.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace pigeon {
namespace {

constexpr double kNotANumber = std::numeric_limits<double>::quiet_NaN();
constexpr double kClearanceBoundMargin = 1e-6;  // m, far above the rounding of FCL's point distances

// One obstacle: its FCL shape, its precomputed path and its current pose.
struct Obstacle {
  ObstacleDescription description;  // normalised: a quadrotor is a Sphere
  fcl::Cylinderd cylinder{1.0, 1.0};
  fcl::Sphered sphere{1.0};
  fcl::Boxd box{1.0, 1.0, 1.0};
  fcl::Transform3d pose = fcl::Transform3d::Identity();
  bool on_ground = false;  // cylinder: centre z fixed at height / 2, motion horizontal
  double horizontal_radius = 0.0;
  // Waypoint path (a loop repeats its first point at the end) and arc length at each point.
  std::vector<Vector3> path;
  std::vector<double> arc_length;
  Vector3 centre = Vector3::Zero();
  Vector3 velocity = Vector3::Zero();

  const fcl::CollisionGeometryd& geometry() const {
    switch (description.shape) {
      case ObstacleShape::Cylinder: return cylinder;
      case ObstacleShape::Sphere: return sphere;
      case ObstacleShape::Box: break;
    }
    return box;
  }

  Vector3 grounded(const Vector3& point) const {
    return on_ground ? Vector3(point.x(), point.y(), 0.5 * description.height) : point;
  }

  void move_along_path(double elapsed) {
    const double total = arc_length.back();
    double travelled = description.waypoint_speed * elapsed;
    if (total <= 0.0) {
      centre = path.front();
      velocity.setZero();
      return;
    }
    if (description.waypoint_loop) {
      travelled = std::fmod(travelled, total);
    } else if (travelled >= total) {
      centre = path.back();
      velocity.setZero();
      return;
    }
    // upper_bound skips zero-length segments (repeated waypoints).
    const auto after = std::upper_bound(arc_length.begin(), arc_length.end(), travelled);
    const std::size_t segment =
        std::min(static_cast<std::size_t>(after - arc_length.begin()), arc_length.size() - 1) - 1;
    const Vector3 step = path[segment + 1] - path[segment];
    const double length = arc_length[segment + 1] - arc_length[segment];
    const Vector3 direction = step / length;
    centre = path[segment] + direction * (travelled - arc_length[segment]);
    velocity = direction * description.waypoint_speed;
  }

  void update(double time) {
    const double elapsed = time - description.start_time;
    switch (description.motion) {
      case ObstacleMotionKind::Static:
        centre = grounded(description.centre);
        velocity.setZero();
        break;
      case ObstacleMotionKind::ConstantVelocity: {
        const bool moving = elapsed >= 0.0;
        velocity = moving ? description.velocity : Vector3::Zero();
        if (on_ground) velocity.z() = 0.0;
        centre = grounded(description.centre) + velocity * (moving ? elapsed : 0.0);
        break;
      }
      case ObstacleMotionKind::Waypoints:
        if (elapsed < 0.0) {
          centre = path.front();
          velocity.setZero();
        } else {
          move_along_path(elapsed);
        }
        break;
    }
    pose.translation() = centre;
  }
};

}  // namespace

struct ObstacleField::Implementation {
  std::vector<Obstacle> obstacles;
  fcl::detail::GJKSolver_libccd<double> solver;
  fcl::Sphered point{0.0};  // the query point as FCL sees it
};

ObstacleField::ObstacleField(const std::vector<ObstacleDescription>& descriptions)
    : implementation_(std::make_unique<Implementation>()) {
  if (descriptions.size() > static_cast<std::size_t>(kMaxTrackedObstacles)) {
    throw std::invalid_argument("obstacles: " + std::to_string(descriptions.size()) + " obstacles: expected at most " +
                                std::to_string(kMaxTrackedObstacles) + " (the law's kMaxTrackedObstacles)");
  }
  implementation_->obstacles.reserve(descriptions.size());
  for (std::size_t k = 0; k < descriptions.size(); ++k) {
    const std::string problem = validate(descriptions[k]);
    if (!problem.empty()) throw std::invalid_argument("obstacles[" + std::to_string(k) + "]." + problem);
    Obstacle obstacle;
    obstacle.description = descriptions[k];
    ObstacleDescription& description = obstacle.description;
    if (description.is_quadrotor) description.shape = ObstacleShape::Sphere;
    switch (description.shape) {
      case ObstacleShape::Cylinder:
        obstacle.cylinder = fcl::Cylinderd(description.radius, description.height);
        obstacle.on_ground = true;
        obstacle.horizontal_radius = description.radius;
        break;
      case ObstacleShape::Sphere:
        obstacle.sphere = fcl::Sphered(description.radius);
        obstacle.horizontal_radius = description.radius;
        break;
      case ObstacleShape::Box:
        obstacle.box = fcl::Boxd(2.0 * description.half_extents);
        obstacle.horizontal_radius = std::hypot(description.half_extents.x(), description.half_extents.y());
        break;
    }
    if (description.motion == ObstacleMotionKind::Waypoints) {
      for (const Vector3& waypoint : description.waypoints) obstacle.path.push_back(obstacle.grounded(waypoint));
      if (description.waypoint_loop) obstacle.path.push_back(obstacle.path.front());
      obstacle.arc_length.push_back(0.0);
      for (std::size_t p = 1; p < obstacle.path.size(); ++p) {
        obstacle.arc_length.push_back(obstacle.arc_length.back() + (obstacle.path[p] - obstacle.path[p - 1]).norm());
      }
    }
    implementation_->obstacles.push_back(std::move(obstacle));
  }
  update(0.0);
}

ObstacleField::~ObstacleField() = default;
ObstacleField::ObstacleField(ObstacleField&&) noexcept = default;
ObstacleField& ObstacleField::operator=(ObstacleField&&) noexcept = default;

int ObstacleField::count() const { return implementation_ ? static_cast<int>(implementation_->obstacles.size()) : 0; }

const ObstacleDescription& ObstacleField::description(int index) const {
  if (index < 0 || index >= count()) {
    throw std::out_of_range("index: " + std::to_string(index) + ": expected 0 <= index < " + std::to_string(count()));
  }
  return implementation_->obstacles[static_cast<std::size_t>(index)].description;
}

void ObstacleField::update(double time) noexcept {
  if (!implementation_ || !std::isfinite(time)) return;
  for (Obstacle& obstacle : implementation_->obstacles) obstacle.update(time);
}

Vector3 ObstacleField::centre(int index) const noexcept {
  if (index < 0 || index >= count()) return Vector3::Constant(kNotANumber);
  return implementation_->obstacles[static_cast<std::size_t>(index)].centre;
}

Vector3 ObstacleField::velocity(int index) const noexcept {
  if (index < 0 || index >= count()) return Vector3::Constant(kNotANumber);
  return implementation_->obstacles[static_cast<std::size_t>(index)].velocity;
}

double ObstacleField::horizontal_radius(int index) const noexcept {
  if (index < 0 || index >= count()) return kNotANumber;
  return implementation_->obstacles[static_cast<std::size_t>(index)].horizontal_radius;
}

namespace {

// FCL's closed-form distance from a point (a sphere of radius 0) to the obstacle, with the nearest
// point on the obstacle when separated. No allocation.
bool point_distance(const fcl::detail::GJKSolver_libccd<double>& solver, const fcl::Sphered& point_shape,
                    const Obstacle& obstacle, const Vector3& point, double* distance, Vector3* nearest) {
  fcl::Transform3d point_pose = fcl::Transform3d::Identity();
  point_pose.translation() = point;
  Vector3 on_point = Vector3::Zero();
  switch (obstacle.description.shape) {
    case ObstacleShape::Cylinder:
      return solver.shapeDistance(point_shape, point_pose, obstacle.cylinder, obstacle.pose, distance, &on_point,
                                  nearest);
    case ObstacleShape::Sphere:
      return solver.shapeDistance(point_shape, point_pose, obstacle.sphere, obstacle.pose, distance, &on_point,
                                  nearest);
    case ObstacleShape::Box: break;
  }
  return solver.shapeDistance(point_shape, point_pose, obstacle.box, obstacle.pose, distance, &on_point, nearest);
}

// The outward normal from the nearest point; on or inside the surface, away from the axis to the
// horizontal footprint (exact for a cylinder, the circumscribed circle for a box).
bool surface_and_normal(bool separated, double distance, const Vector3& point, const Vector3& centre,
                        double horizontal_radius, Vector3* nearest, Vector3* normal) {
  if (separated && distance > 1e-9) {
    *normal = (point - *nearest) / distance;
    return true;
  }
  Vector3 away = point - centre;
  away.z() = 0.0;
  *normal = away.norm() > 1e-9 ? Vector3(away.normalized()) : Vector3::UnitX();
  *nearest = centre + *normal * horizontal_radius;
  nearest->z() = point.z();
  return true;
}

}  // namespace

double ObstacleField::clearance(int index, const Vector3& point) const noexcept {
  if (index < 0 || index >= count() || !point.allFinite()) return kNotANumber;
  const Implementation& implementation = *implementation_;
  const Obstacle& obstacle = implementation.obstacles[static_cast<std::size_t>(index)];
  fcl::Transform3d point_pose = fcl::Transform3d::Identity();
  point_pose.translation() = point;
  double distance = kNotANumber;
  Vector3 nearest;
  const bool separated =
      point_distance(implementation.solver, implementation.point, obstacle, point, &distance, &nearest);
  if (separated) return distance;
  // On or inside the surface: the distance query only says "not separated"; the contact query
  // gives the exact penetration depth for a sphere against these shapes.
  fcl::CollisionRequestd request(1, true);
  fcl::CollisionResultd result;
  fcl::collide(&implementation.point, point_pose, &obstacle.geometry(), obstacle.pose, request, result);
  if (result.numContacts() == 0) return 0.0;
  return -result.getContact(0).penetration_depth;
}

double ObstacleField::minimum_clearance(const Vector3& point, int* closest_index) const noexcept {
  // Every shape lies inside the vertical cylinder of its horizontal radius about its centre, so the
  // distance to that cylinder bounds its clearance from below. An obstacle whose bound is positive
  // (the point is outside it) and beyond the smallest clearance so far by more than FCL's rounding
  // cannot be the closest: FCL is not asked. The obstacle of the least bound is asked first (most
  // often it is the closest, and the rest are then cut), and of equal clearances the lowest index
  // is kept, so the result is that of asking every obstacle in order.
  const auto lower_bound = [this, &point](int k) {
    const Obstacle& obstacle = implementation_->obstacles[static_cast<std::size_t>(k)];
    const double dx = point.x() - obstacle.centre.x(), dy = point.y() - obstacle.centre.y();
    return std::sqrt(dx * dx + dy * dy) - obstacle.horizontal_radius;
  };
  int first = 0;
  double least_bound = std::numeric_limits<double>::infinity();
  for (int k = 0; k < count(); ++k) {
    const double bound = lower_bound(k);
    if (bound < least_bound) {
      least_bound = bound;
      first = k;
    }
  }
  double smallest = std::numeric_limits<double>::infinity();
  int closest = -1;
  const auto consider = [&](int k, double distance) {
    if (distance < smallest || (distance == smallest && k < closest)) {
      smallest = distance;
      closest = k;
    }
  };
  if (count() > 0) consider(first, clearance(first, point));
  for (int k = 0; k < count(); ++k) {
    if (k == first) continue;
    const double bound = lower_bound(k);
    if (bound > 0.0 && bound - kClearanceBoundMargin > smallest) continue;
    consider(k, clearance(k, point));
  }
  if (!point.allFinite() && count() > 0) smallest = kNotANumber;
  if (closest_index != nullptr) *closest_index = closest;
  return smallest;
}

bool ObstacleField::nearest_surface(int index, const Vector3& point, Vector3* nearest, Vector3* normal) const noexcept {
  if (index < 0 || index >= count() || !point.allFinite()) return false;
  const Implementation& implementation = *implementation_;
  const Obstacle& obstacle = implementation.obstacles[static_cast<std::size_t>(index)];
  double distance = kNotANumber;
  const bool separated =
      point_distance(implementation.solver, implementation.point, obstacle, point, &distance, nearest);
  return surface_and_normal(separated, distance, point, obstacle.centre, obstacle.horizontal_radius, nearest, normal);
}

bool nearest_obstacle_surface(const ObstacleGeometry& geometry, const Vector3& point, Vector3* nearest,
                              Vector3* normal) noexcept {
  if (!point.allFinite() || !geometry.centre.allFinite() || !(geometry.horizontal_radius >= 0.0)) return false;
  Obstacle obstacle;
  obstacle.description.shape = geometry.shape;
  switch (geometry.shape) {
    case ObstacleShape::Cylinder:
      if (!(geometry.radius > 0.0 && geometry.height > 0.0)) return false;
      obstacle.cylinder = fcl::Cylinderd(geometry.radius, geometry.height);
      break;
    case ObstacleShape::Sphere:
      if (!(geometry.radius > 0.0)) return false;
      obstacle.sphere = fcl::Sphered(geometry.radius);
      break;
    case ObstacleShape::Box:
      if (!(geometry.half_extents.minCoeff() > 0.0)) return false;
      obstacle.box = fcl::Boxd(2.0 * geometry.half_extents);
      break;
  }
  obstacle.pose.translation() = geometry.centre;
  const fcl::detail::GJKSolver_libccd<double> solver;
  const fcl::Sphered point_shape(0.0);
  double distance = kNotANumber;
  const bool separated = point_distance(solver, point_shape, obstacle, point, &distance, nearest);
  return surface_and_normal(separated, distance, point, geometry.centre, geometry.horizontal_radius, nearest, normal);
}

void ObstacleField::fill_law_inputs(ObstacleInput* out) const noexcept {
  for (int k = 0; k < count(); ++k) {
    const Obstacle& obstacle = implementation_->obstacles[static_cast<std::size_t>(k)];
    out[k].id = k;
    out[k].centre = obstacle.centre;
    out[k].velocity = obstacle.velocity;
    out[k].radius = obstacle.horizontal_radius;
  }
}

}  // namespace pigeon
