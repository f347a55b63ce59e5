// The lockstep simulator: one process, one simulated clock, every vehicle's plant, sensors,
// cascade and law at exact divisions of the physics rate, neighbour state through NetworkModel.
#include "pigeon/lockstep_simulator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "pigeon/braking_stop_point.hpp"
#include "pigeon/range_index.hpp"
#include "pigeon/seed_streams.hpp"
#include "pigeon/step_thread_pool.hpp"

namespace pigeon {
namespace {

// The lockstep step uses at most vehicle_count / this many threads.
constexpr int kVehiclesPerThreadAtLeast = 8;

const SimulationConfig& validated(const SimulationConfig& config) {
  const std::string problem = validate(config);
  if (!problem.empty()) throw std::invalid_argument(problem);
  return config;
}

}  // namespace

// A vehicle of the simulation: its plant and sensors here, everything onboard in its stack. It
// keeps what it heard sorted by sender, one entry per sender it ever heard, so that the law's sums
// run in sender order and its memory grows with what it hears, not with the swarm.
struct LockstepSimulator::Vehicle {
  Vehicle(const SimulationConfig& config, int index)
      : plant(config.vehicle),
        sensors(config.sensors, derived_seed(config.seed, sensor_seed_stream(index))),
        stack(config, 0, config.obstacles.size()) {}
  // Room for senders_expected neighbours without allocating (the heard list and what the law and
  // the filter are given from it grow together).
  void reserve_neighbours(std::size_t senders_expected) {
    heard.reserve(senders_expected);
    stack.reserve_neighbours(senders_expected);
  }
  // The first entry of heard whose sender is not below sender. A round delivers its senders in
  // increasing order, so the search starts where the previous one ended, a few steps from it.
  std::size_t heard_position(int sender) const {
    const auto sender_below = [](const HeardNeighbour& neighbour, int value) { return neighbour.sender < value; };
    std::size_t position = hear_cursor;
    if (position > heard.size() || (position > 0 && heard[position - 1].sender >= sender)) position = 0;
    for (int step = 0; step < 4; ++step) {
      if (position == heard.size() || heard[position].sender >= sender) return position;
      ++position;
    }
    return static_cast<std::size_t>(
        std::lower_bound(heard.begin() + static_cast<std::ptrdiff_t>(position), heard.end(), sender, sender_below) -
        heard.begin());
  }
  void hear(const NeighbourMessage& message, double now) {
    const std::size_t position = heard_position(message.sender);
    hear_cursor = position + 1;
    HeardNeighbour* neighbour = nullptr;
    if (position < heard.size() && heard[position].sender == message.sender) {
      neighbour = &heard[position];
      if (static_cast<std::int64_t>(message.sequence) <= neighbour->sequence) return;  // late or duplicated
    } else {
      // A sender heard for the first time: allocates only beyond the room reserved so far.
      if (heard.size() == heard.capacity()) reserve_neighbours(2 * heard.capacity() + 8);
      neighbour = &*heard.insert(heard.begin() + static_cast<std::ptrdiff_t>(position), HeardNeighbour());
      neighbour->sender = message.sender;
      neighbour->is_consensus_neighbour =
          std::binary_search(consensus_senders.begin(), consensus_senders.end(), message.sender);
    }
    neighbour->sequence = static_cast<std::int64_t>(message.sequence);
    neighbour->send_time = message.send_time;
    neighbour->state = message.state;
    neighbour->received_age = now - message.send_time;
    neighbour->cooperative = message.safety_filtering && !message.failsafe;
    neighbour->link.heard(static_cast<std::int64_t>(message.sequence));
  }
  QuadrotorPlant plant;
  SensorModel sensors;
  VehicleStack stack;
  SensorSample sample;
  Vector4 motor_commands = Vector4::Zero();  // N, held between 250 Hz rate-loop ticks
  std::vector<HeardNeighbour> heard;         // sorted by sender
  std::size_t hear_cursor = 0;               // just after where the last hear() looked
  std::vector<int> consensus_senders;        // sorted: the j with w_ij = 1
  // Its fault (SimulationConfig::vehicle_faults), if any, and where a failsafe holds it.
  const VehicleFault* fault = nullptr;
  bool faulted(double now) const { return fault != nullptr && now >= fault->start_time; }
  bool holds_in_failsafe(double now) const { return faulted(now) && fault->kind == VehicleFaultKind::FailsafeHold; }
  bool failsafe_entered = false;
  Vector3 failsafe_hold = Vector3::Zero();
};

LockstepSimulator::LockstepSimulator(const SimulationConfig& config)
    : config_(validated(config)),
      formation_(config.formation),
      obstacles_(config.obstacles),
      network_(config.network, config.vehicle_count, derived_seed(config.seed, kNetworkSeedStream),
               in_flight_bound(config.network, kLawLoopHz)),
      wind_(config.wind, derived_seed(config.seed, kWindSeedStream)),
      obstacle_inputs_(config.obstacles.size()),
      true_positions_(static_cast<std::size_t>(config.vehicle_count)),
      block_winds_(static_cast<std::size_t>(config.physics_rate_hz / kLawLoopHz)),
      round_messages_(static_cast<std::size_t>(config.vehicle_count)) {
  vehicles_.reserve(static_cast<std::size_t>(config.vehicle_count));
  for (int i = 0; i < config.vehicle_count; ++i) {
    vehicles_.emplace_back(config, i);
    Vehicle& vehicle = vehicles_.back();
    const double yaw = config.initial_yaws.empty() ? 0.0 : config.initial_yaws[i];
    vehicle.plant.reset_to_hover(config.initial_positions[i], yaw);
    Vector2 initial_direction = formation_.description().centre_velocity.head<2>();
    if (initial_direction.norm() < 1e-9) initial_direction = Vector2(1.0, 0.0);
    vehicle.stack.reset(yaw, initial_direction);
  }
  for (const VehicleFault& fault : config_.vehicle_faults) vehicles_[fault.vehicle].fault = &fault;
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
  for (int part = 0; part < threads; ++part) delivery_parts_.push_back(network_.delivery_part());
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
  return vehicles_.at(static_cast<std::size_t>(vehicle)).stack.controller_output();
}

const SafetyOutput& LockstepSimulator::last_safety_output(int vehicle) const {
  return vehicles_.at(static_cast<std::size_t>(vehicle)).stack.safety_output();
}

const std::vector<HeardNeighbour>& LockstepSimulator::heard_neighbours(int vehicle) const {
  return vehicles_.at(static_cast<std::size_t>(vehicle)).heard;
}

VehicleStack& LockstepSimulator::vehicle_stack(int vehicle) {
  return vehicles_.at(static_cast<std::size_t>(vehicle)).stack;
}

const VehicleStack& LockstepSimulator::vehicle_stack(int vehicle) const {
  return vehicles_.at(static_cast<std::size_t>(vehicle)).stack;
}

// The vehicle's law tick: its stack takes what it heard, its formation slot now and the
// obstacles as the field has them now (their shapes from the field too, for the filter).
VehicleStackInputs LockstepSimulator::law_tick_inputs(int index) noexcept {
  Vehicle& vehicle = vehicles_[index];
  VehicleStackInputs inputs;
  inputs.now = time();
  inputs.sample = &vehicle.sample;
  inputs.formation = &formation_;
  inputs.own_reference = formation_.reference(index, inputs.now);
  inputs.reference_acceleration = formation_.reference_acceleration(index, inputs.now);
  inputs.heard = vehicle.heard.data();
  inputs.heard_count = static_cast<int>(vehicle.heard.size());
  inputs.obstacles = obstacle_inputs_.data();
  inputs.obstacle_count = static_cast<int>(obstacle_inputs_.size());
  inputs.surfaces = &obstacles_;
  if (vehicle.holds_in_failsafe(inputs.now)) {
    // Frozen: the law holds where braking from the failsafe's start stops it (as the vehicle's mode
    // logic does), with no one to follow or avoid.
    if (!vehicle.failsafe_entered) {
      const KinematicState& estimate = vehicle.stack.state_estimate();
      vehicle.failsafe_hold =
          braking_stop_point(estimate.position, estimate.velocity, own_braking_deceleration(config_.safety));
    }
    vehicle.failsafe_entered = true;
    inputs.own_reference = KinematicState{vehicle.failsafe_hold, Vector3::Zero()};
    inputs.reference_acceleration = Vector3::Zero();
    inputs.heard_count = 0;
    inputs.obstacle_count = 0;
  }
  inputs.filter_suspended = vehicle.faulted(inputs.now);  // switched off or frozen: U passes
  return inputs;
}

void LockstepSimulator::run_law(int index) noexcept { vehicles_[index].stack.law_step(law_tick_inputs(index)); }

template <typename Work>
void LockstepSimulator::for_each_vehicle(Work& work) noexcept {
  if (pool_) {
    pool_->run(config_.vehicle_count, work);
  } else {
    work(0, config_.vehicle_count);
  }
}

template <typename Work>
void LockstepSimulator::for_each_vehicle_part(Work& work) noexcept {
  if (pool_) {
    pool_->run_parts(config_.vehicle_count, work);
  } else {
    work(0, 0, config_.vehicle_count);
  }
}

bool LockstepSimulator::due(std::uint64_t step, int loop_hz) const noexcept {
  return step % static_cast<std::uint64_t>(config_.physics_rate_hz / loop_hz) == 0;
}

// The point mass: the plant's position and velocity follow the controller's U exactly; its attitude
// and motors stay as they were set at the start (level hover).
void LockstepSimulator::step_point_mass(Vehicle& vehicle, double dt) noexcept {
  QuadrotorState state = vehicle.plant.state();
  const Vector3& acceleration = vehicle.stack.command();  // U, or the filter's u
  state.position += state.velocity * dt + 0.5 * acceleration * (dt * dt);
  state.velocity += acceleration * dt;
  vehicle.plant.set_state(state);
}

void LockstepSimulator::sense(Vehicle& vehicle) noexcept {
  vehicle.sample = vehicle.sensors.sample(vehicle.plant.state(), 1.0 / kRateLoopHz);
  vehicle.stack.update_state_estimate(vehicle.sample, 1.0 / kRateLoopHz);
}

// Vehicles begin..end-1 (four plants at a time, in SIMD lanes) through the steps [first, last) of
// one law period: record, sense, the law at first when due, the attitude and rate loops, the plant;
// then the sensors of last, when last is a law tick that reads them. What a vehicle computes in
// these steps depends on nothing another vehicle computes in them, so running them vehicle by
// vehicle (its state stays in cache) gives the bits that running them step by step gives.
void LockstepSimulator::advance_vehicles(int begin, int end, std::uint64_t first, std::uint64_t last,
                                         SimulationRecord* record) noexcept {
  const double dt = 1.0 / config_.physics_rate_hz;
  const std::uint64_t record_divisor = static_cast<std::uint64_t>(config_.physics_rate_hz / config_.record_rate_hz);
  const bool law_at_first = due(first, kLawLoopHz);
  const bool sense_at_last = due(last, kLawLoopHz) && due(last, kRateLoopHz);
  for (int i = begin; i < end; i += 4) {
    const int lanes = std::min(4, end - i);
    for (std::uint64_t step = first; step < last; ++step) {
      const bool rate_due = due(step, kRateLoopHz), attitude_due = due(step, kAttitudeLoopHz);
      const bool law_due = step == first && law_at_first;
      for (int lane = 0; lane < lanes; ++lane) {
        const int index = i + lane;
        Vehicle& vehicle = vehicles_[index];
        if (record != nullptr && step % record_divisor == 0) record_vehicle(record, sample_of(step), step, index);
        if (law_due) {
          run_law(index);  // its sensors were read before the neighbour states went out
        } else if (rate_due) {
          sense(vehicle);
        }
        if (attitude_due) vehicle.stack.attitude_step(vehicle.sample, 1.0 / kAttitudeLoopHz);
        if (rate_due) vehicle.motor_commands = vehicle.stack.rate_step(vehicle.sample, 1.0 / kRateLoopHz);
      }
      if (config_.vehicle_model == VehicleModel::PointMass) {
        for (int lane = 0; lane < lanes; ++lane) step_point_mass(vehicles_[i + lane], dt);
        continue;
      }
      const Vector3& wind = block_winds_[static_cast<std::size_t>(step - first)];
      step_plants(
          i, i + lanes, [this](int k) -> QuadrotorPlant& { return vehicles_[k].plant; },
          [this](int k) -> const Vector4& { return vehicles_[k].motor_commands; }, wind, dt);
    }
    if (sense_at_last) {
      for (int lane = 0; lane < lanes; ++lane) sense(vehicles_[i + lane]);
    }
  }
}

NeighbourMessage LockstepSimulator::neighbour_message(int index, double now) const noexcept {
  NeighbourMessage message;
  message.sender = index;
  message.sequence = next_sequence_;
  message.send_time = now;
  message.state = vehicles_[index].stack.state_estimate();  // what the vehicle believes, as it would send it
  const Vehicle& vehicle = vehicles_[index];
  const bool reports_fault = vehicle.faulted(now) && vehicle.fault->reported;
  message.safety_filtering = config_.safety_filter == SafetyFilterKind::Barrier && !reports_fault;
  message.failsafe = reports_fault && vehicle.fault->kind == VehicleFaultKind::FailsafeHold;
  return message;
}

// At a law tick every vehicle broadcasts what it believes and hears what is due. The draws of the
// broadcasts and the deliveries to each receiver run on the pool's threads; queueing the
// broadcasts and returning the delivered bodies run on the caller's, in vehicle order. Without
// latency and jitter the round needs no queues: each receiver finds its senders in range.
void LockstepSimulator::exchange_neighbour_states(double now) noexcept {
  const int count = config_.vehicle_count;
  for (int i = 0; i < count; ++i) true_positions_[i] = vehicles_[i].plant.state().position;
  network_.update_positions(true_positions_.data());
  const auto hear = [this, now](int receiver, const NeighbourMessage& message) {
    vehicles_[receiver].hear(message, now);
  };
  if (network_.immediate_round_possible()) {
    auto compose = [this, now](int begin, int end) {
      for (int i = begin; i < end; ++i) round_messages_[i] = neighbour_message(i, now);
    };
    for_each_vehicle(compose);
    auto deliver = [this, &hear](int part, int begin, int end) {
      network_.deliver_round_immediately(
          begin, end, delivery_parts_[static_cast<std::size_t>(part)],
          [this](int sender) -> const NeighbourMessage& { return round_messages_[sender]; }, hear);
    };
    for_each_vehicle_part(deliver);
    network_.finish_immediate_round(delivery_parts_.data(), delivery_parts_.size());
  } else {
    auto decide = [this, now](int begin, int end) {
      for (int i = begin; i < end; ++i) network_.decide(neighbour_message(i, now), now);
    };
    for_each_vehicle(decide);
    network_.commit_decided();
    auto deliver = [this, now, &hear](int part, int begin, int end) {
      network_.deliver_part(now, begin, end, delivery_parts_[static_cast<std::size_t>(part)], hear);
    };
    for_each_vehicle_part(deliver);
    for (NetworkModel::DeliveryPart& part : delivery_parts_) network_.finish_delivery(part);
  }
  ++next_sequence_;
  obstacles_.update(now);
  obstacles_.fill_law_inputs(obstacle_inputs_.data());
}

// At a law tick, once: the sensors (unless the last block read them) and the neighbour round.
void LockstepSimulator::open_round() noexcept {
  if (opened_step_ == step_count_) return;
  if (due(step_count_, kRateLoopHz) && sensed_step_ != step_count_) {
    auto sense_all = [this](int begin, int end) {
      for (int i = begin; i < end; ++i) sense(vehicles_[i]);
    };
    for_each_vehicle(sense_all);
  }
  exchange_neighbour_states(time());
  opened_step_ = step_count_;
}

// The steps [step_count_, last), last at most the next law tick.
void LockstepSimulator::advance_block(std::uint64_t last, SimulationRecord* record) noexcept {
  const std::uint64_t first = step_count_;
  const double dt = 1.0 / config_.physics_rate_hz;
  for (std::uint64_t step = first; step < last; ++step) {
    block_winds_[static_cast<std::size_t>(step - first)] =
        wind_.step(dt);  // its draws depend on nothing the vehicles do
  }
  if (due(first, kLawLoopHz)) open_round();
  auto advance = [this, first, last, record](int begin, int end) { advance_vehicles(begin, end, first, last, record); };
  for_each_vehicle(advance);
  step_count_ = last;
  sensed_step_ = last;
  if (record != nullptr) {
    const std::uint64_t record_divisor = static_cast<std::uint64_t>(config_.physics_rate_hz / config_.record_rate_hz);
    for (std::uint64_t step = (first + record_divisor - 1) / record_divisor * record_divisor; step < last;
         step += record_divisor) {
      record_shared(record, sample_of(step), step, false);
    }
  }
}

std::uint64_t LockstepSimulator::sample_of(std::uint64_t step) const noexcept {
  return step / static_cast<std::uint64_t>(config_.physics_rate_hz / config_.record_rate_hz) - first_recorded_sample_;
}

std::uint64_t LockstepSimulator::next_law_step() const noexcept {
  const std::uint64_t period = static_cast<std::uint64_t>(config_.physics_rate_hz / kLawLoopHz);
  return (step_count_ / period + 1) * period;
}

void LockstepSimulator::step() noexcept { advance(1); }

void LockstepSimulator::advance(std::uint64_t steps) noexcept {
  const std::uint64_t target = step_count_ + steps;
  while (step_count_ < target) advance_block(std::min(target, next_law_step()), nullptr);
}

// One vehicle at one sample, into recent_, of which the metrics see every vehicle and the record keeps
// the stored ones (lockstep_recording.cpp; the obstacle clearance comes in record_shared).
void LockstepSimulator::record_vehicle(SimulationRecord*, std::size_t sample, std::uint64_t step, int index) noexcept {
  const std::size_t row = (sample % recent_samples_) * vehicles_.size() + static_cast<std::size_t>(index);
  const Vehicle& vehicle = vehicles_[index];
  const QuadrotorState& state = vehicle.plant.state();
  const double now = static_cast<double>(step) / config_.physics_rate_hz;
  const Vector3 attitude = euler_angles_from_quaternion(state.attitude);
  const Vector3 reference = formation_.reference(index, now).position;
  SimulationRecord& recent = recent_;
  for (int axis = 0; axis < 3; ++axis) {
    recent.positions[3 * row + axis] = state.position[axis];
    recent.velocities[3 * row + axis] = state.velocity[axis];
    recent.roll_pitch_yaw[3 * row + axis] = attitude[axis];
    recent.reference_positions[3 * row + axis] = reference[axis];
    recent.commanded_accelerations[3 * row + axis] = vehicle.stack.command()[axis];
  }
  const LawOutput& controller = vehicle.stack.controller_output();
  const SafetyOutput& safety = vehicle.stack.safety_output();
  recent.detected_obstacles[row] = controller.detected_obstacle_count;
  recent.collision_active[row] = controller.collision_active_count;
  recent.safety_acted[row] = safety.acted ? 1 : 0;
  recent.safety_active_constraints[row] = safety.active_constraints;
  recent.safety_corrections[row] = safety.correction;
  recent.safety_relaxed[row] = safety.relaxed ? 1 : 0;
}

// Every vehicle's clearance at the sample of recent_ from row base, on the pool's threads (const
// queries of the field: the same bits on any number of threads).
void LockstepSimulator::record_clearances(std::size_t base) noexcept {
  const int obstacle_count = obstacles_.count();
  auto clearances = [this, base, obstacle_count](int begin, int end) {
    for (int n = begin; n < end; ++n) {
      const std::size_t row = base + static_cast<std::size_t>(n);
      const Vector3 position(recent_.positions[3 * row], recent_.positions[3 * row + 1],
                             recent_.positions[3 * row + 2]);
      recent_.obstacle_clearances[row] =
          obstacle_count > 0 ? obstacles_.minimum_clearance(position) : std::numeric_limits<double>::infinity();
    }
  };
  for_each_vehicle(clearances);
}

std::uint64_t LockstepSimulator::total_steps() const noexcept {
  return static_cast<std::uint64_t>(std::llround(config_.duration * config_.physics_rate_hz));
}

SimulationRecord LockstepSimulator::run(const std::function<bool(double)>& progress, double progress_interval) {
  SimulationRecord result;
  start_record(&result);
  const std::uint64_t total_steps = this->total_steps();
  const std::uint64_t progress_steps =
      std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(progress_interval * config_.physics_rate_hz)));
  while (step_count_ < total_steps) {
    const std::uint64_t next_progress = (step_count_ / progress_steps + 1) * progress_steps;
    advance_block(std::min({total_steps, next_law_step(), next_progress}), &result);
    if (progress && step_count_ % progress_steps == 0 && !progress(time())) break;
  }
  finish_record(&result);
  return result;
}

void LockstepSimulator::finish_record(SimulationRecord* record) {
  SimulationRecord& result = *record;
  const std::uint64_t record_divisor = static_cast<std::uint64_t>(config_.physics_rate_hz / config_.record_rate_hz);
  const std::size_t final_sample =
      static_cast<std::size_t>((step_count_ + record_divisor - 1) / record_divisor - first_recorded_sample_);
  for (int i = 0; i < config_.vehicle_count; ++i) record_vehicle(&result, final_sample, step_count_, i);
  record_shared(&result, final_sample, step_count_, true);
  result.metrics = metrics_->finish();
  result.network = network_.counters();
  for (const Vehicle& vehicle : vehicles_) {
    result.rejected_law_inputs += vehicle.stack.rejected_input_count();
    const SafetyStatistics& safety = vehicle.stack.safety_statistics();
    result.safety_totals.steps += safety.steps;
    result.safety_totals.acted_steps += safety.acted_steps;
    result.safety_totals.relaxed_steps += safety.relaxed_steps;
    result.safety_totals.relaxed_episodes += safety.relaxed_episodes;
    result.safety_totals.obstacle_relaxed_steps += safety.obstacle_relaxed_steps;
    result.safety_totals.correction_sum += safety.correction_sum;
  }
  result.wall_time_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - record_start_).count();
}

}  // namespace pigeon
