// The APF and NMPC baselines: what each term does against closed forms, rejection of bad input,
// validation, and no heap allocation in update() or in the lockstep simulator's step() with either
// controller. Eigen allocates with malloc, not operator new, so this test counts malloc itself.
#include <malloc.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "pigeon/artificial_potential_field.hpp"
#include "pigeon/lockstep_simulator.hpp"
#include "pigeon/model_predictive_controller.hpp"
#include "test_support.hpp"

extern "C" void* __libc_malloc(std::size_t size);
extern "C" void* __libc_calloc(std::size_t count, std::size_t size);
extern "C" void* __libc_realloc(void* pointer, std::size_t size);
extern "C" void __libc_free(void* pointer);

namespace {
std::atomic<long long> malloc_calls{0};
}

// glibc lets a program replace malloc, calloc, realloc and free together.
extern "C" void* malloc(std::size_t size) {
  ++malloc_calls;
  return __libc_malloc(size);
}
extern "C" void* calloc(std::size_t count, std::size_t size) {
  ++malloc_calls;
  return __libc_calloc(count, size);
}
extern "C" void* realloc(void* pointer, std::size_t size) {
  ++malloc_calls;
  return __libc_realloc(pointer, size);
}
extern "C" void free(void* pointer) { __libc_free(pointer); }

using namespace pigeon;

namespace {

KinematicState state(const Vector3& position, const Vector3& velocity = Vector3::Zero()) {
  KinematicState result;
  result.position = position;
  result.velocity = velocity;
  return result;
}

LawInputs inputs_at(const KinematicState& own, const KinematicState& reference) {
  LawInputs inputs;
  inputs.own = own;
  inputs.own_reference = reference;
  return inputs;
}

ObstacleInput obstacle(int id, const Vector3& centre, double radius, const Vector3& velocity = Vector3::Zero()) {
  ObstacleInput result;
  result.id = id;
  result.centre = centre;
  result.radius = radius;
  result.velocity = velocity;
  return result;
}

void test_potential_field_attraction_is_quadratic_then_conic() {
  ArtificialPotentialFieldParameters parameters;
  ArtificialPotentialField field(parameters);
  const KinematicState slot = state(Vector3(0.0, 0.0, 2.0));
  LawOutput near = field.update(inputs_at(state(Vector3(1.0, 0.0, 2.0)), slot), 0.05);
  CHECK_NEAR(near.acceleration.x(), -parameters.attractive_gain * 1.0, 1e-12);
  CHECK_NEAR(near.acceleration.y(), 0.0, 1e-12);
  // Far from the slot the pull has the constant magnitude k_att * conic_distance.
  LawOutput far = field.update(inputs_at(state(Vector3(0.0, -20.0, 2.0)), slot), 0.05);
  CHECK_NEAR(far.formation_term.norm(), parameters.attractive_gain * parameters.conic_distance, 1e-9);
  CHECK(far.formation_term.y() > 0.0);
  // Damping on the velocity error, feed-forward of the reference acceleration.
  LawInputs moving = inputs_at(state(Vector3(0.0, 0.0, 2.0), Vector3(0.5, 0.0, 0.0)), slot);
  moving.reference_acceleration = Vector3(0.0, 0.3, 0.0);
  LawOutput damped = field.update(moving, 0.05);
  CHECK_NEAR(damped.acceleration.x(), -parameters.damping_gain * 0.5, 1e-12);
  CHECK_NEAR(damped.acceleration.y(), 0.3, 1e-12);
  CHECK(damped.detected_obstacle_count == 0 && damped.collision_active_count == 0);
}

void test_potential_field_repulsion_and_rotation() {
  ArtificialPotentialFieldParameters parameters;
  ArtificialPotentialField field(parameters);
  // Slot 5 m ahead along +x, an obstacle straight in between: 1 m from the surface.
  const KinematicState own = state(Vector3(0.0, 0.0, 2.0));
  const KinematicState slot = state(Vector3(5.0, 0.0, 2.0));
  const ObstacleInput pole = obstacle(3, Vector3(1.5, 0.0, 0.0), 0.5);
  LawInputs inputs = inputs_at(own, slot);
  inputs.obstacles = &pole;
  inputs.obstacle_count = 1;
  LawOutput output = field.update(inputs, 0.05);
  const double repulsion = firas_repulsion(1.0, parameters.obstacle_influence, parameters.obstacle_gain);
  CHECK(repulsion > 0.0);
  CHECK_NEAR(output.obstacle_term.x(), -repulsion, 1e-9);  // straight back, away from the pole
  // Attraction and repulsion would cancel on this line: the rotational term leads round it.
  CHECK_NEAR(std::fabs(output.obstacle_term.y()), parameters.rotational_ratio * repulsion, 1e-9);
  CHECK(output.detected_obstacle_count == 1);
  // The side is kept on the next call even when the vehicle drifts across the line.
  const double side = output.obstacle_term.y();
  inputs.own.position.y() = -0.01 * (side > 0.0 ? 1.0 : -1.0);
  LawOutput next = field.update(inputs, 0.05);
  CHECK(next.obstacle_term.y() * side > 0.0);
  // Out of the influence distance the obstacle does nothing.
  const ObstacleInput far_pole = obstacle(4, Vector3(0.0, 3.0, 0.0), 0.5);
  inputs.obstacles = &far_pole;
  LawOutput unaffected = field.update(inputs, 0.05);
  CHECK(unaffected.obstacle_term.norm() == 0.0);
  CHECK(unaffected.detected_obstacle_count == 0);
  CHECK_NEAR(firas_repulsion(parameters.obstacle_influence, parameters.obstacle_influence, 1.0), 0.0, 0.0);
  CHECK(std::isfinite(firas_repulsion(-0.3, 2.0, 1.0)) && firas_repulsion(-0.3, 2.0, 1.0) > 0.0);
}

void test_potential_field_neighbours_and_rejection() {
  ArtificialPotentialFieldParameters parameters;
  ArtificialPotentialField field(parameters);
  NeighbourInput neighbour;
  neighbour.state = state(Vector3(1.0, 0.0, 2.0));
  LawInputs inputs = inputs_at(state(Vector3(0.0, 0.0, 2.0)), state(Vector3(0.0, 0.0, 2.0)));
  inputs.neighbours = &neighbour;
  inputs.neighbour_count = 1;
  LawOutput pushed = field.update(inputs, 0.05);
  CHECK(pushed.collision_term.x() < 0.0);
  CHECK(pushed.collision_active_count == 1);
  neighbour.state.position.x() = parameters.neighbour_influence + 0.1;
  CHECK(field.update(inputs, 0.05).collision_term.norm() == 0.0);

  inputs.own.position.x() = std::numeric_limits<double>::quiet_NaN();
  LawOutput rejected = field.update(inputs, 0.05);
  CHECK(rejected.input_rejected);
  CHECK(rejected.acceleration.allFinite());
  CHECK(field.rejected_input_count() == 1);

  ArtificialPotentialFieldParameters bad;
  bad.obstacle_influence = -1.0;
  bool threw = false;
  try {
    ArtificialPotentialField invalid(bad);
  } catch (const std::invalid_argument& error) {
    threw = std::string(error.what()).find("obstacle_influence") == 0;
  }
  CHECK(threw);
}

void test_saturation_matches_the_papers_rule() {
  bool speed_limited = false;
  bool acceleration_limited = false;
  const Vector3 limited = saturate_acceleration(Vector3(30.0, 0.0, 0.0), Vector3(1.9, 0.0, 0.0), 2.0, 5.0, 0.05,
                                                &speed_limited, &acceleration_limited);
  CHECK(acceleration_limited && speed_limited);
  CHECK_NEAR((Vector3(1.9, 0.0, 0.0) + 0.05 * limited).norm(), 2.0, 1e-12);
}

void test_model_predictive_tracks_its_slot() {
  ModelPredictiveParameters parameters;
  ModelPredictiveController controller(parameters);
  const KinematicState slot = state(Vector3(0.0, 0.0, 2.0));
  LawOutput at_slot = controller.update(inputs_at(slot, slot), 0.05);
  CHECK(at_slot.acceleration.norm() < 1e-6);
  controller.reset();
  LawOutput behind = controller.update(inputs_at(state(Vector3(-2.0, 0.0, 1.0)), slot), 0.05);
  CHECK(behind.acceleration.x() > 0.5);
  CHECK(behind.acceleration.z() > 0.2);
  CHECK(std::fabs(behind.acceleration.y()) < 1e-6);
  CHECK(behind.acceleration.norm() <= parameters.a_max + 1e-12);
  // The plan ends near the slot: the horizon is long enough to get there.
  const Eigen::MatrixXd& planned = controller.planned_positions();
  CHECK(planned.rows() == parameters.horizon_steps);
  CHECK(std::fabs(planned(parameters.horizon_steps - 1, 0)) < 1.0);
}

double closest_predicted_approach(const ModelPredictiveController& controller, const ObstacleInput& target,
                                  double step) {
  const Eigen::MatrixXd& planned = controller.planned_positions();
  double closest = std::numeric_limits<double>::infinity();
  for (int k = 0; k < planned.rows(); ++k) {
    const double t = (k + 1) * step;
    const Vector2 predicted = target.centre.head<2>() + t * target.velocity.head<2>();
    closest = std::fmin(closest, (Vector2(planned(k, 0), planned(k, 1)) - predicted).norm());
  }
  return closest;
}

void test_model_predictive_avoids_static_and_moving_obstacles() {
  ModelPredictiveParameters parameters;
  const double safety = 0.3 + parameters.vehicle_radius + parameters.obstacle_margin;
  // The slot runs along +x at 1 m/s through a pole just off the line.
  {
    ModelPredictiveController controller(parameters);
    const ObstacleInput pole = obstacle(0, Vector3(1.2, 0.05, 2.0), 0.3);
    LawInputs inputs = inputs_at(state(Vector3(0.0, 0.0, 2.0), Vector3(1.0, 0.0, 0.0)),
                                 state(Vector3(0.0, 0.0, 2.0), Vector3(1.0, 0.0, 0.0)));
    inputs.obstacles = &pole;
    inputs.obstacle_count = 1;
    LawOutput output = controller.update(inputs, 0.05);
    CHECK(closest_predicted_approach(controller, pole, parameters.prediction_step) > 0.85 * safety);
    CHECK(output.acceleration.y() < 0.0);  // turns away from the pole's side (it is at +y)
    CHECK(output.detected_obstacle_count == 1);
  }
  // A quadrotor coming head-on at 1 m/s, 0.1 m off the line: the plan keeps clear of where it
  // will be, not of where it is.
  {
    ModelPredictiveController controller(parameters);
    const ObstacleInput intruder = obstacle(1, Vector3(3.0, 0.1, 2.0), 0.25, Vector3(-1.0, 0.0, 0.0));
    LawInputs inputs = inputs_at(state(Vector3(0.0, 0.0, 2.0), Vector3(1.0, 0.0, 0.0)),
                                 state(Vector3(0.0, 0.0, 2.0), Vector3(1.0, 0.0, 0.0)));
    inputs.obstacles = &intruder;
    inputs.obstacle_count = 1;
    for (int call = 0; call < 3; ++call) controller.update(inputs, 0.05);
    const double moving_safety = 0.25 + parameters.vehicle_radius + parameters.obstacle_margin;
    CHECK(closest_predicted_approach(controller, intruder, parameters.prediction_step) > 0.85 * moving_safety);
    // A plan that took the obstacle to stand still would fly into where it is going.
    ModelPredictiveController unaware(parameters);
    ObstacleInput frozen = intruder;
    frozen.velocity.setZero();
    inputs.obstacles = &frozen;
    for (int call = 0; call < 3; ++call) unaware.update(inputs, 0.05);
    CHECK(closest_predicted_approach(unaware, intruder, parameters.prediction_step) < 0.6 * moving_safety);
  }
}

void test_model_predictive_validation_and_rejection() {
  ModelPredictiveParameters bad;
  bad.horizon_steps = 1;
  bool threw = false;
  try {
    ModelPredictiveController invalid(bad);
  } catch (const std::invalid_argument& error) {
    threw = std::string(error.what()).find("horizon_steps") == 0;
  }
  CHECK(threw);
  ModelPredictiveController controller;
  LawInputs inputs = inputs_at(state(Vector3(0.0, 0.0, 2.0)), state(Vector3(1.0, 0.0, 2.0)));
  const LawOutput good = controller.update(inputs, 0.05);
  inputs.own.velocity.x() = std::numeric_limits<double>::infinity();
  const LawOutput rejected = controller.update(inputs, 0.05);
  CHECK(rejected.input_rejected);
  CHECK(rejected.acceleration.isApprox(good.acceleration));
  CHECK(controller.rejected_input_count() == 1);
  CHECK(controller.update(inputs_at(state(Vector3::Zero()), state(Vector3::Zero())), 0.0).input_rejected);
}

void test_updates_do_not_allocate() {
  std::vector<NeighbourInput> neighbours(6);
  std::vector<ObstacleInput> obstacles(12);
  for (int k = 0; k < 6; ++k) neighbours[k].state = state(Vector3(0.4 * k, 0.8, 2.0), Vector3(0.2, 0.0, 0.0));
  for (int k = 0; k < 12; ++k)
    obstacles[k] = obstacle(k, Vector3(0.7 * k, 0.3 * k - 1.0, 2.0), 0.3, Vector3(k % 2 ? -1.0 : 0.0, 0.0, 0.0));
  LawInputs inputs = inputs_at(state(Vector3(0.0, 0.0, 2.0), Vector3(1.0, 0.0, 0.0)),
                               state(Vector3(1.0, 0.0, 2.0), Vector3(1.0, 0.0, 0.0)));
  inputs.neighbours = neighbours.data();
  inputs.neighbour_count = 6;
  inputs.obstacles = obstacles.data();
  inputs.obstacle_count = 12;
  ArtificialPotentialField field;
  ModelPredictiveController controller;
  controller.update(inputs, 0.05);
  const long long before = malloc_calls.load();
  double sum = 0.0;
  for (int call = 0; call < 200; ++call) {
    inputs.own.position.x() = 0.01 * call;
    sum += field.update(inputs, 0.05).acceleration.norm();
    sum += controller.update(inputs, 0.05).acceleration.norm();
  }
  CHECK(malloc_calls.load() == before);
  CHECK(std::isfinite(sum) && sum > 0.0);
}

SimulationConfig baseline_config(FormationController controller) {
  SimulationConfig config;
  config.vehicle_count = 3;
  for (int i = 0; i < 3; ++i) {
    config.initial_positions.emplace_back(2.0 * i - 2.0, 4.0, 2.0);
    config.formation.offsets.emplace_back(2.0 * i - 2.0, 0.0, 0.0);
    for (int j = 0; j < 3; ++j) {
      if (i != j) config.edges.emplace_back(j, i);
    }
  }
  config.formation.centre_start = Vector3(0.0, 4.0, 2.0);
  config.formation.centre_velocity = Vector3(0.0, -1.0, 0.0);
  config.formation.centre_start_time = 0.5;
  ObstacleDescription parked;
  parked.is_quadrotor = true;
  parked.shape = ObstacleShape::Sphere;
  parked.radius = 0.25;
  parked.centre = Vector3(0.2, 0.0, 2.0);
  config.obstacles.push_back(parked);
  ObstacleDescription crossing = parked;
  crossing.centre = Vector3(6.0, -2.0, 2.0);
  crossing.motion = ObstacleMotionKind::ConstantVelocity;
  crossing.velocity = Vector3(-1.0, 0.0, 0.0);
  config.obstacles.push_back(crossing);
  config.duration = 8.0;
  config.network.latency = 0.01;
  config.network.loss_probability = 0.05;
  config.controller = controller;
  return config;
}

void test_simulator_runs_each_controller_without_allocating() {
  for (FormationController controller :
       {FormationController::ArtificialPotentialField, FormationController::ModelPredictive}) {
    LockstepSimulator simulator(baseline_config(controller));
    for (int step = 0; step < 1000; ++step) simulator.step();
    const long long before = malloc_calls.load();
    for (int step = 0; step < 5000; ++step) simulator.step();
    CHECK(malloc_calls.load() == before);
    for (int i = 0; i < 3; ++i) {
      CHECK(simulator.vehicle_state(i).position.allFinite());
      // The vehicles have moved along the formation's path.
      CHECK(simulator.vehicle_state(i).position.y() < 0.0);
    }
  }
  SimulationConfig invalid = baseline_config(FormationController::ModelPredictive);
  invalid.model_predictive.prediction_step = 0.0;
  CHECK(validate(invalid).find("model_predictive.prediction_step") == 0);
  invalid.controller = FormationController::PaperLaw;
  CHECK(validate(invalid).empty());  // the baselines' parameters only matter when they fly
  SimulationConfig bad_field = baseline_config(FormationController::ArtificialPotentialField);
  bad_field.potential_field.attractive_gain = 0.0;
  CHECK(validate(bad_field).find("potential_field.attractive_gain") == 0);
}

}  // namespace

int main() {
  const long long before_probe = malloc_calls.load();
  void* probe = std::malloc(64);
  CHECK(malloc_calls.load() == before_probe + 1);  // the counter counts
  std::free(probe);

  test_potential_field_attraction_is_quadratic_then_conic();
  test_potential_field_repulsion_and_rotation();
  test_potential_field_neighbours_and_rejection();
  test_saturation_matches_the_papers_rule();
  test_model_predictive_tracks_its_slot();
  test_model_predictive_avoids_static_and_moving_obstacles();
  test_model_predictive_validation_and_rejection();
  test_updates_do_not_allocate();
  test_simulator_runs_each_controller_without_allocating();
  return pigeon_test::test_exit_code();
}
