// The lockstep simulator: one process, one simulated clock, every vehicle's plant, sensors,
// cascade and law at exact divisions of the physics rate, neighbour state through NetworkModel.
#include "pigeon/lockstep_simulator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "pigeon/range_index.hpp"
#include "pigeon/step_thread_pool.hpp"

namespace pigeon {
namespace {

// The lockstep step uses at most vehicle_count / this many threads.
constexpr int kVehiclesPerThreadAtLeast = 8;

// Extrapolating a silent neighbour further than this is guesswork, not avoidance.
constexpr double kMaxExtrapolation = 1.0;  // s

std::uint64_t mix_seed(std::uint64_t seed, std::uint64_t stream) {
  // splitmix64 of (seed, stream): independent, reproducible generator seeds per vehicle and model.
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (stream + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

const SimulationConfig& validated(const SimulationConfig& config) {
  const std::string problem = validate(config);
  if (!problem.empty()) throw std::invalid_argument(problem);
  return config;
}

}  // namespace

// What a vehicle last heard from one sender. A vehicle keeps these sorted by sender, one per
// sender it ever heard, so the law's sums run in sender order and its memory grows with what it
// hears, not with the swarm.
struct HeardNeighbour {
  int sender = 0;
  bool is_consensus_neighbour = false;
  std::uint64_t sequence = 0;
  double send_time = 0.0;
  KinematicState state;
};

struct LockstepSimulator::Vehicle {
  Vehicle(const SimulationConfig& config, int index)
      : plant(config.vehicle),
        cascade(config.vehicle, config.cascade),
        sensors(config.sensors, mix_seed(config.seed, 1000 + static_cast<std::uint64_t>(index))),
        law(config.law),
        potential_field(config.controller == FormationController::ArtificialPotentialField
                            ? config.potential_field
                            : ArtificialPotentialFieldParameters()),
        model_predictive(config.controller == FormationController::ModelPredictive
                             ? std::make_unique<ModelPredictiveController>(config.model_predictive)
                             : nullptr),
        safety(config.safety_filter == SafetyFilterKind::Barrier ? config.safety : SafetyParameters()) {
    safety_obstacles.reserve(config.obstacles.size());
  }
  // Room for senders_expected neighbours without allocating (the heard list and what the law and
  // the filter are given from it grow together).
  void reserve_neighbours(std::size_t senders_expected) {
    heard.reserve(senders_expected);
    neighbour_inputs.reserve(senders_expected);
    safety_neighbours.reserve(senders_expected);
  }
  void hear(const NeighbourMessage& message) {
    const auto later_sender =
        std::lower_bound(heard.begin(), heard.end(), message.sender,
                         [](const HeardNeighbour& neighbour, int sender) { return neighbour.sender < sender; });
    HeardNeighbour* neighbour = nullptr;
    if (later_sender != heard.end() && later_sender->sender == message.sender) {
      neighbour = &*later_sender;
      if (message.sequence <= neighbour->sequence) return;  // late or duplicated
    } else {
      // A sender heard for the first time: allocates only beyond the room reserved so far.
      const std::size_t position = static_cast<std::size_t>(later_sender - heard.begin());
      if (heard.size() == heard.capacity()) reserve_neighbours(2 * heard.capacity() + 8);
      neighbour = &*heard.insert(heard.begin() + static_cast<std::ptrdiff_t>(position), HeardNeighbour());
      neighbour->sender = message.sender;
      neighbour->is_consensus_neighbour =
          std::binary_search(consensus_senders.begin(), consensus_senders.end(), message.sender);
    }
    neighbour->sequence = message.sequence;
    neighbour->send_time = message.send_time;
    neighbour->state = message.state;
  }
  QuadrotorPlant plant;
  VehicleCascade cascade;
  SensorModel sensors;
  FormationAvoidanceLaw law;
  ArtificialPotentialField potential_field;
  std::unique_ptr<ModelPredictiveController> model_predictive;  // only when it is the controller
  SafetyFilter safety;
  SensorSample sample;
  LawOutput law_output;
  SafetyOutput safety_output;
  Vector4 motor_commands = Vector4::Zero();  // N, held between 250 Hz rate-loop ticks
  std::vector<HeardNeighbour> heard;         // sorted by sender
  std::vector<int> consensus_senders;        // sorted: the j with w_ij = 1
  std::vector<NeighbourInput> neighbour_inputs;
  std::vector<SafetyNeighbour> safety_neighbours;
  std::vector<SafetyObstacle> safety_obstacles;
};

LockstepSimulator::LockstepSimulator(const SimulationConfig& config)
    : config_(validated(config)),
      formation_(config.formation),
      obstacles_(config.obstacles),
      network_(config.network, config.vehicle_count, mix_seed(config.seed, 1),
               in_flight_bound(config.network, kLawLoopHz)),
      wind_(config.wind, mix_seed(config.seed, 2)),
      obstacle_inputs_(config.obstacles.size()),
      true_positions_(static_cast<std::size_t>(config.vehicle_count)) {
  vehicles_.reserve(static_cast<std::size_t>(config.vehicle_count));
  for (int i = 0; i < config.vehicle_count; ++i) {
    vehicles_.emplace_back(config, i);
    Vehicle& vehicle = vehicles_.back();
    const double yaw = config.initial_yaws.empty() ? 0.0 : config.initial_yaws[i];
    vehicle.plant.reset_to_hover(config.initial_positions[i], yaw);
    vehicle.cascade.reset(yaw);
    Vector2 initial_direction = formation_.description().centre_velocity.head<2>();
    if (initial_direction.norm() < 1e-9) initial_direction = Vector2(1.0, 0.0);
    vehicle.law.reset(initial_direction);
  }
  for (const auto& edge : config.edges) vehicles_[edge.second].consensus_senders.push_back(edge.first);
  for (Vehicle& vehicle : vehicles_) {
    std::sort(vehicle.consensus_senders.begin(), vehicle.consensus_senders.end());
    vehicle.consensus_senders.erase(std::unique(vehicle.consensus_senders.begin(), vehicle.consensus_senders.end()),
                                    vehicle.consensus_senders.end());
  }
  reserve_neighbours_from_initial_range();
  // Below a few vehicles per thread, handing the parts over costs more than the parts (the result
  // is the same either way).
  const int threads = std::min(config.threads, std::max(1, config.vehicle_count / kVehiclesPerThreadAtLeast));
  if (threads > 1) pool_ = std::make_unique<StepThreadPool>(threads);
  obstacles_.update(0.0);
}

LockstepSimulator::~LockstepSimulator() = default;

// Every vehicle gets room for twice the vehicles in range at the start (plus 16), so that a swarm
// whose neighbourhoods do not grow never allocates; with an unlimited range, for all of them.
void LockstepSimulator::reserve_neighbours_from_initial_range() {
  const int count = config_.vehicle_count;
  const std::size_t others = static_cast<std::size_t>(count - 1);
  if (!std::isfinite(config_.network.range)) {
    for (Vehicle& vehicle : vehicles_) vehicle.reserve_neighbours(others);
    return;
  }
  RangeIndex initial_range(count, config_.network.range);
  initial_range.index(config_.initial_positions.data());
  for (int i = 0; i < count; ++i) {
    std::size_t in_range = 0;
    initial_range.for_each_within(i, [&in_range](int) { ++in_range; });
    vehicles_[i].reserve_neighbours(std::min(others, 2 * in_range + 16));
  }
}

const QuadrotorState& LockstepSimulator::vehicle_state(int vehicle) const {
  return vehicles_.at(static_cast<std::size_t>(vehicle)).plant.state();
}

const LawOutput& LockstepSimulator::last_law_output(int vehicle) const {
  return vehicles_.at(static_cast<std::size_t>(vehicle)).law_output;
}

const SafetyOutput& LockstepSimulator::last_safety_output(int vehicle) const {
  return vehicles_.at(static_cast<std::size_t>(vehicle)).safety_output;
}

// The filter sees what the vehicle knows: its own estimate, every neighbour as last heard and how
// old that is, and the obstacles' nearest surface points from FCL, measured from its estimate.
void LockstepSimulator::run_safety_filter(int index, double now) noexcept {
  Vehicle& vehicle = vehicles_[index];
  const Vector3& own_position = vehicle.sample.kinematics.position;
  vehicle.safety_neighbours.clear();  // capacity reserved: no allocation
  for (const HeardNeighbour& heard : vehicle.heard) {
    SafetyNeighbour neighbour;
    neighbour.position = heard.state.position;
    neighbour.velocity = heard.state.velocity;
    neighbour.age = now - heard.send_time;
    vehicle.safety_neighbours.push_back(neighbour);
  }
  vehicle.safety_obstacles.clear();
  const double range = config_.safety.range;
  for (int k = 0; k < obstacles_.count(); ++k) {
    const Vector3 offset = own_position - obstacles_.centre(k);
    if (offset.head<2>().norm() - obstacles_.horizontal_radius(k) > range) continue;  // cheap cut before FCL
    SafetyObstacle obstacle;
    if (!obstacles_.nearest_surface(k, own_position, &obstacle.nearest_point, &obstacle.normal)) continue;
    obstacle.velocity = obstacles_.velocity(k);
    vehicle.safety_obstacles.push_back(obstacle);
  }
  SafetyInputs inputs;
  inputs.own = vehicle.sample.kinematics;
  inputs.desired_acceleration = vehicle.law_output.acceleration;
  inputs.neighbours = vehicle.safety_neighbours.data();
  inputs.neighbour_count = static_cast<int>(vehicle.safety_neighbours.size());
  inputs.obstacles = vehicle.safety_obstacles.data();
  inputs.obstacle_count = static_cast<int>(vehicle.safety_obstacles.size());
  vehicle.safety_output = vehicle.safety.filter(inputs);
  vehicle.law_output.acceleration = vehicle.safety_output.acceleration;
}

void LockstepSimulator::run_law(int index) noexcept {
  Vehicle& vehicle = vehicles_[index];
  const double now = time();
  vehicle.neighbour_inputs.clear();  // capacity reserved: no allocation
  for (const HeardNeighbour& heard : vehicle.heard) {
    const double age = now - heard.send_time;
    NeighbourInput input;
    input.is_fresh = age <= config_.neighbour_timeout;
    input.is_consensus_neighbour = heard.is_consensus_neighbour;
    input.state = heard.state;
    if (!input.is_fresh) {
      input.state.position += heard.state.velocity * std::fmin(age, kMaxExtrapolation);
    }
    input.formation_reference = formation_.reference(heard.sender, heard.send_time);
    vehicle.neighbour_inputs.push_back(input);
  }
  LawInputs inputs;
  inputs.own = vehicle.cascade.state_estimate();
  inputs.own_reference = formation_.reference(index, now);
  inputs.reference_acceleration = formation_.reference_acceleration(index, now);
  inputs.neighbours = vehicle.neighbour_inputs.data();
  inputs.neighbour_count = static_cast<int>(vehicle.neighbour_inputs.size());
  inputs.obstacles = obstacle_inputs_.data();
  inputs.obstacle_count = static_cast<int>(obstacle_inputs_.size());
  constexpr double law_period = 1.0 / kLawLoopHz;
  switch (config_.controller) {
    case FormationController::ArtificialPotentialField:
      vehicle.law_output = vehicle.potential_field.update(inputs, law_period);
      break;
    case FormationController::ModelPredictive:
      vehicle.law_output = vehicle.model_predictive->update(inputs, law_period);
      break;
    case FormationController::PaperLaw:
    default: vehicle.law_output = vehicle.law.update(inputs, law_period); break;
  }
  if (config_.safety_filter == SafetyFilterKind::Barrier) run_safety_filter(index, now);
  vehicle.cascade.set_acceleration_command(vehicle.law_output.acceleration);
}

template <typename Work>
void LockstepSimulator::for_each_vehicle(Work& work) noexcept {
  if (pool_) {
    pool_->run(config_.vehicle_count, work);
  } else {
    work(0, config_.vehicle_count);
  }
}

// Per vehicle, the loops due in a step touch only that vehicle (its sensors, cascade, law, plant),
// so they run on the pool's threads in any split; what couples the vehicles (the network, the
// obstacles' motion, the wind) runs on the caller's thread in between, in vehicle order.
void LockstepSimulator::step() noexcept {
  const int rate = config_.physics_rate_hz;
  const bool rate_due = step_count_ % static_cast<std::uint64_t>(rate / kRateLoopHz) == 0;
  const bool attitude_due = step_count_ % static_cast<std::uint64_t>(rate / kAttitudeLoopHz) == 0;
  const bool law_due = step_count_ % static_cast<std::uint64_t>(rate / kLawLoopHz) == 0;
  const double now = time();
  const int count = config_.vehicle_count;
  const double dt = 1.0 / rate;
  const Vector3 wind = wind_.step(dt);  // its draws depend on nothing the vehicles do

  auto sense = [this](int begin, int end) {
    for (int i = begin; i < end; ++i) {
      Vehicle& vehicle = vehicles_[i];
      vehicle.sample = vehicle.sensors.sample(vehicle.plant.state(), 1.0 / kRateLoopHz);
      vehicle.cascade.update_state_estimate(vehicle.sample, 1.0 / kRateLoopHz);
    }
  };
  auto actuate = [this, rate_due, attitude_due, &wind, dt](int begin, int end) {
    if (attitude_due || rate_due) {
      for (int i = begin; i < end; ++i) {
        Vehicle& vehicle = vehicles_[i];
        if (attitude_due) vehicle.cascade.update_attitude(vehicle.sample, 1.0 / kAttitudeLoopHz);
        if (rate_due) vehicle.motor_commands = vehicle.cascade.update_rate(vehicle.sample, 1.0 / kRateLoopHz);
      }
    }
    step_plants(
        begin, end, [this](int i) -> QuadrotorPlant& { return vehicles_[i].plant; },
        [this](int i) -> const Vector4& { return vehicles_[i].motor_commands; }, wind, dt);
  };
  if (!law_due) {
    auto sense_and_actuate = [&](int begin, int end) {
      if (rate_due) sense(begin, end);
      actuate(begin, end);
    };
    for_each_vehicle(sense_and_actuate);
    ++step_count_;
    return;
  }
  if (rate_due) for_each_vehicle(sense);
  for (int i = 0; i < count; ++i) true_positions_[i] = vehicles_[i].plant.state().position;
  network_.update_positions(true_positions_.data());
  for (int i = 0; i < count; ++i) {
    NeighbourMessage message;
    message.sender = i;
    message.sequence = next_sequence_;
    message.send_time = now;
    message.state = vehicles_[i].cascade.state_estimate();  // what the vehicle believes, as it would send it
    network_.broadcast(message, now);
  }
  ++next_sequence_;
  network_.deliver(now, [this](int receiver, const NeighbourMessage& message) { vehicles_[receiver].hear(message); });
  obstacles_.update(now);
  obstacles_.fill_law_inputs(obstacle_inputs_.data());
  auto law = [this](int begin, int end) {
    for (int i = begin; i < end; ++i) run_law(i);
  };
  for_each_vehicle(law);
  for_each_vehicle(actuate);
  ++step_count_;
}

void LockstepSimulator::record(SimulationRecord* record) const {
  const double now = time();
  record->times.push_back(now);
  const int obstacle_count = obstacles_.count();
  for (const int i : record->recorded_vehicles) {
    const Vehicle& vehicle = vehicles_[i];
    const QuadrotorState& state = vehicle.plant.state();
    const Vector3 attitude = euler_angles_from_quaternion(state.attitude);
    const Vector3 reference = formation_.reference(i, now).position;
    for (int axis = 0; axis < 3; ++axis) {
      record->positions.push_back(state.position[axis]);
      record->velocities.push_back(state.velocity[axis]);
      record->roll_pitch_yaw.push_back(attitude[axis]);
      record->reference_positions.push_back(reference[axis]);
      record->commanded_accelerations.push_back(vehicle.law_output.acceleration[axis]);
    }
    record->obstacle_clearances.push_back(obstacle_count > 0 ? obstacles_.minimum_clearance(state.position)
                                                             : std::numeric_limits<double>::infinity());
    record->detected_obstacles.push_back(vehicle.law_output.detected_obstacle_count);
    record->collision_active.push_back(vehicle.law_output.collision_active_count);
    record->safety_acted.push_back(vehicle.safety_output.acted ? 1 : 0);
    record->safety_active_constraints.push_back(vehicle.safety_output.active_constraints);
    record->safety_corrections.push_back(vehicle.safety_output.correction);
    record->safety_relaxed.push_back(vehicle.safety_output.relaxed ? 1 : 0);
  }
  for (int k = 0; k < obstacle_count; ++k) {
    const Vector3 centre = obstacles_.centre(k);
    for (int axis = 0; axis < 3; ++axis) record->obstacle_centres.push_back(centre[axis]);
  }
}

SimulationRecord LockstepSimulator::run(const std::function<bool(double)>& progress, double progress_interval) {
  const auto wall_start = std::chrono::steady_clock::now();
  SimulationRecord result;
  result.recorded_vehicles = config_.recorded_vehicles;
  if (result.recorded_vehicles.empty()) {
    result.recorded_vehicles.resize(static_cast<std::size_t>(config_.vehicle_count));
    for (int i = 0; i < config_.vehicle_count; ++i) result.recorded_vehicles[i] = i;
  }
  result.vehicle_count = static_cast<int>(result.recorded_vehicles.size());
  result.obstacle_count = obstacles_.count();
  const std::uint64_t total_steps =
      static_cast<std::uint64_t>(std::llround(config_.duration * config_.physics_rate_hz));
  const std::uint64_t record_divisor = static_cast<std::uint64_t>(config_.physics_rate_hz / config_.record_rate_hz);
  const std::size_t samples = static_cast<std::size_t>(total_steps / record_divisor + 2);
  const std::size_t vehicles = result.recorded_vehicles.size();
  result.times.reserve(samples);
  for (auto* series : {&result.positions, &result.velocities, &result.roll_pitch_yaw, &result.reference_positions,
                       &result.commanded_accelerations}) {
    series->reserve(samples * vehicles * 3);
  }
  result.obstacle_clearances.reserve(samples * vehicles);
  result.detected_obstacles.reserve(samples * vehicles);
  result.collision_active.reserve(samples * vehicles);
  for (auto* series : {&result.safety_acted, &result.safety_active_constraints, &result.safety_relaxed}) {
    series->reserve(samples * vehicles);
  }
  result.safety_corrections.reserve(samples * vehicles);
  result.obstacle_centres.reserve(samples * static_cast<std::size_t>(obstacles_.count()) * 3);

  const std::uint64_t progress_steps =
      std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(progress_interval * config_.physics_rate_hz)));
  while (step_count_ < total_steps) {
    if (step_count_ % record_divisor == 0) {
      obstacles_.update(time());
      record(&result);
    }
    step();
    if (progress && step_count_ % progress_steps == 0 && !progress(time())) break;
  }
  obstacles_.update(time());
  record(&result);
  result.network = network_.counters();
  for (const Vehicle& vehicle : vehicles_) {
    result.rejected_law_inputs += vehicle.law.rejected_input_count() + vehicle.potential_field.rejected_input_count() +
                                  (vehicle.model_predictive ? vehicle.model_predictive->rejected_input_count() : 0);
    const SafetyStatistics& safety = vehicle.safety.statistics();
    result.safety_totals.steps += safety.steps;
    result.safety_totals.acted_steps += safety.acted_steps;
    result.safety_totals.relaxed_steps += safety.relaxed_steps;
    result.safety_totals.relaxed_episodes += safety.relaxed_episodes;
    result.safety_totals.correction_sum += safety.correction_sum;
  }
  result.wall_time_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

}  // namespace pigeon
