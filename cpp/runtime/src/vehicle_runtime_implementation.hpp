// VehicleRuntime's state, shared by the files that hold its parts: the loop steps
// (vehicle_runtime.cpp) and the receive callbacks (vehicle_runtime_receivers.cpp). Private to the
// runtime's sources.
#pragma once

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <climits>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "pigeon/formation_reference.hpp"
#include "pigeon/loop_rates.hpp"
#include "pigeon/obstacle_field.hpp"
#include "pigeon/runtime_config_json.hpp"
#include "pigeon/seqlock.hpp"
#include "pigeon/sized_messages.hpp"
#include "pigeon/vehicle_runtime.hpp"
#include "pigeon/vehicle_stack.hpp"
#include "pigeon_msgs/command_t.hpp"
#include "pigeon_msgs/controller_telemetry_t.hpp"
#include "pigeon_msgs/heartbeat_t.hpp"
#include "pigeon_msgs/loop_timing_t.hpp"
#include "pigeon_msgs/motor_command_t.hpp"
#include "pigeon_msgs/neighbour_state_t.hpp"
#include "pigeon_msgs/obstacle_list_t.hpp"
#include "pigeon_msgs/sensor_sample_t.hpp"
#include "runtime_messages.hpp"

namespace pigeon {
namespace vehicle_runtime_parts {

// VehicleMode is sent as the messages' mode: each enumerator is the MODE_* constant of its name.
using Telemetry = pigeon_msgs::controller_telemetry_t;
static_assert(static_cast<std::int8_t>(VehicleMode::Waiting) == Telemetry::MODE_WAITING, "VehicleMode::Waiting");
static_assert(static_cast<std::int8_t>(VehicleMode::Formation) == Telemetry::MODE_FORMATION, "VehicleMode::Formation");
static_assert(static_cast<std::int8_t>(VehicleMode::FailsafeHold) == Telemetry::MODE_FAILSAFE_HOLD,
              "VehicleMode::FailsafeHold");
static_assert(static_cast<std::int8_t>(VehicleMode::FailsafeDescend) == Telemetry::MODE_FAILSAFE_DESCEND,
              "VehicleMode::FailsafeDescend");
static_assert(static_cast<std::int8_t>(VehicleMode::Landing) == Telemetry::MODE_LANDING, "VehicleMode::Landing");
static_assert(static_cast<std::int8_t>(VehicleMode::Landed) == Telemetry::MODE_LANDED, "VehicleMode::Landed");

// Obstacle positions are extrapolated from the last list at most this far ahead.
constexpr double kMaxObstacleExtrapolation = 0.5;  // s

constexpr std::int64_t kNotMeasured = INT64_MIN;

// The latest sensor sample, as handed from the receive thread to the loops.
struct SensorHandover {
  std::int64_t sequence = -1;
  std::int64_t utime = 0;
  double receive_time = 0.0;  // s, CLOCK_MONOTONIC
  double flight_time = 0.0;   // s
  std::int8_t flight_state = pigeon_msgs::sensor_sample_t::FLIGHT_WAITING;
  double position[3] = {0.0, 0.0, 0.0};
  double velocity[3] = {0.0, 0.0, 0.0};
  double roll_pitch_yaw[3] = {0.0, 0.0, 0.0};
  double body_rates[3] = {0.0, 0.0, 0.0};
};

struct ObstacleHandover {
  int count = 0;
  double flight_time = 0.0;  // s, at which the poses hold
  int id[kRuntimeMaxObstacles];
  double centre[kRuntimeMaxObstacles][3];
  double velocity[kRuntimeMaxObstacles][3];
  double radius[kRuntimeMaxObstacles];  // of the footprint
  // The shape, for the safety filter's nearest points (plain values: the seqlock copies bytes).
  std::int8_t shape[kRuntimeMaxObstacles];  // ObstacleShape
  double shape_radius[kRuntimeMaxObstacles];
  double height[kRuntimeMaxObstacles];
  double half_extents[kRuntimeMaxObstacles][3];
};

// The obstacles of the last OBSTACLES list, moved on to the law tick, as the safety filter asks
// for their nearest surface points (FCL, through the geometry layer).
class HeardObstacleSurfaces final : public ObstacleSurfaces {
 public:
  explicit HeardObstacleSurfaces(const ObstacleHandover& snapshot) : snapshot_(snapshot) {}
  void set_ahead(double ahead) noexcept { ahead_ = ahead; }
  bool nearest_surface(int k, const Vector3& point, Vector3* nearest, Vector3* normal) const noexcept override {
    if (k < 0 || k >= snapshot_.count) return false;
    ObstacleGeometry geometry;
    geometry.shape = static_cast<ObstacleShape>(snapshot_.shape[k]);
    geometry.radius = snapshot_.shape_radius[k];
    geometry.height = snapshot_.height[k];
    geometry.half_extents = to_vector(snapshot_.half_extents[k]);
    geometry.horizontal_radius = snapshot_.radius[k];
    geometry.centre = to_vector(snapshot_.centre[k]) + to_vector(snapshot_.velocity[k]) * ahead_;
    return nearest_obstacle_surface(geometry, point, nearest, normal);
  }

 private:
  const ObstacleHandover& snapshot_;
  double ahead_ = 0.0;  // s past the list's flight time
};

inline std::vector<int> consensus_senders(const SimulationConfig& config, int vehicle_id) {
  std::vector<int> senders;
  for (const auto& edge : config.edges) {
    if (edge.second == vehicle_id) senders.push_back(edge.first);
  }
  return senders;
}

inline const SimulationConfig& checked(const SimulationConfig& config, int vehicle_id) {
  const std::string problem = validate_runtime_config(config);
  if (!problem.empty()) throw std::invalid_argument(problem);
  if (vehicle_id < 0 || vehicle_id >= config.vehicle_count) {
    throw std::invalid_argument("id: " + std::to_string(vehicle_id) + ": expected a vehicle id in [0, " +
                                std::to_string(config.vehicle_count - 1) + "]");
  }
  return config;
}

}  // namespace vehicle_runtime_parts

// The parts above are named for the runtime's sources only (this header is included by them alone).
using namespace vehicle_runtime_parts;

struct VehicleRuntime::Implementation {
  Implementation(const SimulationConfig& config_in, int id_in, const VehicleSafetyParameters& safety_in,
                 const AuthenticationKeys& keys_in)
      : config(checked(config_in, id_in)),
        id(id_in),
        safety(safety_in),
        keys(keys_in),
        authentication(keys_in),
        formation(config.formation),
        stack(config, static_cast<std::size_t>(config.vehicle_count), static_cast<std::size_t>(kRuntimeMaxObstacles)),
        table(config.vehicle_count, id, config.neighbour_timeout, consensus_senders(config, id)),
        yaw_hold(config.initial_yaws.empty() ? 0.0 : config.initial_yaws[static_cast<std::size_t>(id)]),
        neighbour_clocks(static_cast<std::size_t>(config.vehicle_count)),
        neighbour_clock_ahead_us(new std::atomic<std::int64_t>[static_cast<std::size_t>(config.vehicle_count)]),
        // validates the safety parameters; a hold holds where braking at the filter's a_b stops it
        mode_logic(with_blind_descent(safety, config.vehicle), kRateLoopHz, own_braking_deceleration(config.safety)),
        heard(static_cast<std::size_t>(config.vehicle_count)),
        neighbour_ages(static_cast<std::size_t>(config.vehicle_count), -1.0),
        obstacle_inputs(static_cast<std::size_t>(kRuntimeMaxObstacles)),
        obstacle_surfaces(obstacle_snapshot),
        sensors_channel_name(sensors_channel(id)),
        motors_channel_name(motors_channel(id)),
        telemetry_channel_name(telemetry_channel(id)),
        loop_timing_channel_name(loop_timing_channel(id)) {
    for (int j = 0; j < config.vehicle_count; ++j) neighbour_clock_ahead_us[j].store(kNotMeasured);
    weight = config.vehicle.mass * kGravity;
    hover_thrust = weight / 4.0;
    descent_thrust =
        std::max(0.0, (config.vehicle.mass * kGravity - config.vehicle.linear_drag.z() * safety.descent_speed) / 4.0);
    initial_direction = config.formation.centre_velocity.head<2>();
    if (initial_direction.norm() < 1e-9) initial_direction = Vector2(1.0, 0.0);
    initial_direction.normalize();
    stack.reset(yaw_hold, initial_direction);

    motor_message.vehicle_id = id;
    motor_message.sensor_sequence = -1;
    motor_buffer.reserve_for(motor_message);
    neighbour_message.sender_id = id;
    neighbour_buffer.reserve_for(neighbour_message);
    telemetry_message.vehicle_id = id;
    size_controller_telemetry(&telemetry_message, config.vehicle_count, kRuntimeMaxObstacles);
    telemetry_message.visible_obstacle_count = kRuntimeMaxObstacles;  // the buffer holds the longest
    telemetry_buffer.reserve_for(telemetry_message);
    telemetry_message.visible_obstacle_count = 0;
    // One decode target per obstacle count: decoding a list then never resizes an array.
    obstacle_decodes.resize(static_cast<std::size_t>(kRuntimeMaxObstacles) + 1);
    for (int count = 0; count <= kRuntimeMaxObstacles; ++count)
      size_obstacle_list(&obstacle_decodes[static_cast<std::size_t>(count)], count);
    const char* loop_names[] = {"law", "attitude", "rate"};
    prepare_loop_timing(&loop_timing_message, id, loop_names, 3);
    loop_timing_buffer.reserve_for(loop_timing_message);
    heartbeat_message.process_name = "pigeon-vehicle-node";
    heartbeat_message.sender_id = id;
    heartbeat_message.process_id = static_cast<std::int32_t>(getpid());
    heartbeat_message.cpu = -1;
    heartbeat_buffer.reserve_for(heartbeat_message);
  }

  SensorSample to_sample(const SensorHandover& sensors) const noexcept {
    SensorSample sample;
    sample.kinematics.position = to_vector(sensors.position);
    sample.kinematics.velocity = to_vector(sensors.velocity);
    sample.roll_pitch_yaw = to_vector(sensors.roll_pitch_yaw);
    sample.body_rates = to_vector(sensors.body_rates);
    return sample;
  }

  // The latest sensor sample, or the last one copied out when the copy overlapped a write
  // (sequence -1 when none ever arrived).
  const SensorHandover& latest_sensors() noexcept {
    sensors.load(&sensor_copy);
    return sensor_copy;
  }

  // The onboard state estimate, brought up to the latest sample: each sample is taken in once, by
  // whichever loop sees it first, dt after the previous one on the plant's flight clock.
  const KinematicState& state_estimate(const SensorHandover& sensors) noexcept {
    if (sensors.sequence >= 0 && sensors.sequence != estimated_sequence) {
      const double dt = estimated_sequence >= 0 ? sensors.flight_time - estimated_flight_time : 0.0;
      stack.update_state_estimate(to_sample(sensors), dt > 0.0 ? dt : 1.0 / kRateLoopHz);
      estimated_sequence = sensors.sequence;
      estimated_flight_time = sensors.flight_time;
    }
    return stack.state_estimate();
  }

  // The flight clock: the plant's, carried by the last sample, advanced by the local clock since.
  double flight_clock(const SensorHandover& sensors, double now) noexcept {
    if (sensors.sequence < 0) return flight_time;
    double clock = sensors.flight_time;
    if (sensors.flight_state == pigeon_msgs::sensor_sample_t::FLIGHT_FLYING)
      clock += std::max(0.0, now - sensors.receive_time);
    flight_time = std::max(flight_time, clock);
    return flight_time;
  }

  // What tells this run from an earlier one of the same id, in NEIGHBOUR_STATE and MOTORS_<id>:
  // the wall clock of the first loop step, whichever loop runs first.
  void note_start(const RuntimeTime& now) noexcept {
    if (start_utime == 0) start_utime = now.utime;
  }

  int fill_obstacle_inputs(double now) noexcept {
    obstacles.load(&obstacle_snapshot);  // when it overlaps a write, the last copy stands
    const double ahead = std::clamp(now - obstacle_snapshot.flight_time, 0.0, kMaxObstacleExtrapolation);
    obstacle_surfaces.set_ahead(ahead);
    for (int k = 0; k < obstacle_snapshot.count; ++k) {
      ObstacleInput& input = obstacle_inputs[static_cast<std::size_t>(k)];
      input.id = obstacle_snapshot.id[k];
      input.velocity = to_vector(obstacle_snapshot.velocity[k]);
      input.centre = to_vector(obstacle_snapshot.centre[k]) + input.velocity * ahead;
      input.radius = obstacle_snapshot.radius[k];
    }
    return obstacle_snapshot.count;
  }

  void fill_telemetry(const RuntimeTime& now, const SensorHandover& sensors, bool fresh,
                      const KinematicState& reference, int obstacle_count, const SensorSample& sample) noexcept {
    pigeon_msgs::controller_telemetry_t& t = telemetry_message;
    const LawOutput& law_output = stack.controller_output();
    const SafetyOutput& safety_output = stack.safety_output();
    t.utime = now.utime;
    t.sequence = telemetry_sequence++;
    t.flight_time = flight_time;
    t.mode = static_cast<std::int8_t>(mode_logic.mode());
    t.sensors_fresh = fresh;
    t.sensor_age = sensors.sequence >= 0 ? now.monotonic - sensors.receive_time : -1.0;
    copy_vector(sample.kinematics.position, t.position);
    copy_vector(sample.kinematics.velocity, t.velocity);
    copy_vector(reference.position, t.reference_position);
    copy_vector(law_output.formation_term, t.formation_term);
    copy_vector(law_output.collision_term, t.collision_term);
    copy_vector(law_output.obstacle_term, t.obstacle_term);
    copy_vector(law_output.acceleration, t.acceleration);
    t.flight_direction[0] = law_output.flight_direction.x();
    t.flight_direction[1] = law_output.flight_direction.y();
    t.speed_limited = law_output.speed_limited;
    t.acceleration_limited = law_output.acceleration_limited;
    t.input_rejected = law_output.input_rejected;
    t.detected_obstacle_count = law_output.detected_obstacle_count;
    t.visible_obstacle_count = 0;
    const Vector2 own_xy = sample.kinematics.position.head<2>();
    for (int k = 0; k < obstacle_count; ++k) {
      const ObstacleInput& obstacle = obstacle_inputs[static_cast<std::size_t>(k)];
      if (obstacle_in_field_of_view(own_xy, law_output.flight_direction, obstacle.centre.head<2>(), obstacle.radius,
                                    config.law)) {
        t.visible_obstacle_ids[t.visible_obstacle_count++] = obstacle.id;
      }
    }
    t.collision_active_count = law_output.collision_active_count;
    t.safety_enabled = stack.filters();
    t.safety_acted = safety_output.acted;
    t.safety_relaxed = safety_output.relaxed;
    t.safety_constraint_count = safety_output.constraint_count;
    t.safety_active_constraints = safety_output.active_constraints;
    t.safety_correction = safety_output.correction;
    copy_vector(stack.command(), t.safe_acceleration);
    t.safety_relaxed_episodes = stack.safety_statistics().relaxed_episodes;
    t.collective_thrust = stack.cascade().attitude_setpoint().collective_thrust;
    for (int motor = 0; motor < 4; ++motor) t.motor_thrust[motor] = motor_thrusts[motor];
    t.mixer_saturated = stack.cascade().last_mixer_output().saturated;
    for (int j = 0; j < config.vehicle_count; ++j) {
      const double age = neighbour_ages[static_cast<std::size_t>(j)];
      t.neighbour_age[j] = age;
      t.neighbour_fresh[j] = age >= 0.0 && age <= config.neighbour_timeout ? 1 : 0;
    }
    const NeighbourCounters counters = table.counters();
    t.neighbour_messages_accepted = static_cast<std::int64_t>(counters.accepted);
    t.rejected_non_finite = static_cast<std::int64_t>(counters.non_finite);
    t.rejected_unknown_sender = static_cast<std::int64_t>(counters.unknown_sender);
    t.rejected_duplicate = static_cast<std::int64_t>(counters.duplicate);
    t.rejected_older_sequence = static_cast<std::int64_t>(counters.older_sequence);
    t.rejected_malformed = static_cast<std::int64_t>(counters.malformed);
    t.law_inputs_rejected = static_cast<std::int64_t>(stack.rejected_input_count());
    t.sensor_samples_received = static_cast<std::int64_t>(sensor_samples_received.load(std::memory_order_relaxed));
    t.sensor_samples_rejected = static_cast<std::int64_t>(sensor_samples_rejected.load(std::memory_order_relaxed));
    t.sensor_silence_episodes = static_cast<std::int64_t>(mode_logic.sensor_silence_episodes());
    t.obstacle_lists_received = static_cast<std::int64_t>(obstacle_lists_received.load(std::memory_order_relaxed));
    const AuthenticationCounters authentication_counts = authentication.counters();
    t.rejected_unauthenticated = static_cast<std::int64_t>(authentication_counts.unauthenticated);
    t.rejected_bad_tag = static_cast<std::int64_t>(authentication_counts.bad_tag);
    t.rejected_replay = static_cast<std::int64_t>(authentication_counts.replay);
    t.rejected_rate_limited = static_cast<std::int64_t>(authentication_counts.rate_limited +
                                                        datagrams_over_source_rate.load(std::memory_order_relaxed));
    t.signature_checks = static_cast<std::int64_t>(authentication_counts.signature_checks);
    t.authentication_enabled = keys.enabled;
    t.station_silence_episodes = static_cast<std::int64_t>(mode_logic.station_silence_episodes());
    t.station_silence = station_silence(now);
    for (int j = 0; j < config.vehicle_count; ++j) {
      const std::int64_t ahead = neighbour_clock_ahead_us[j].load(std::memory_order_relaxed);
      t.neighbour_clock_offset_ms[j] = ahead == kNotMeasured ? std::nanf("") : static_cast<float>(ahead * 1e-3);
    }
    t.auth_tag_length = keys.enabled ? kSwarmTagBytes : 0;
  }

  // s since the last station command taken (-1: none yet), on the stream clock of now.
  double station_silence(const RuntimeTime& now) const noexcept {
    const std::int64_t heard = station_heard_utime.load(std::memory_order_relaxed);
    return heard == kNotMeasured ? -1.0 : std::max(0.0, static_cast<double>(now.utime - heard) * 1e-6);
  }

  static VehicleSafetyParameters with_blind_descent(VehicleSafetyParameters safety,
                                                    const QuadrotorParameters& vehicle) {
    if (vehicle.linear_drag.z() > 0.0) safety.blind_descent_time_constant = vehicle.mass / vehicle.linear_drag.z();
    return safety;
  }

  const SimulationConfig config;
  const int id;
  const VehicleSafetyParameters safety;
  const AuthenticationKeys keys;
  ReceiveAuthentication authentication;
  FormationReference formation;
  VehicleStack stack;  // estimator, controller, safety filter, cascade: as in the lockstep simulator
  NeighbourTable table;
  double yaw_hold;
  double weight = 0.0;  // N
  double hover_thrust = 0.0;
  double descent_thrust = 0.0;
  Vector2 initial_direction = Vector2(1.0, 0.0);

  // Hand-over from the receive thread.
  Seqlock<SensorHandover> sensors;
  Seqlock<ObstacleHandover> obstacles;
  std::atomic<bool> land_requested{false};
  std::atomic<bool> stop{false};
  std::atomic<std::uint64_t> sensor_samples_received{0};
  std::atomic<std::uint64_t> sensor_samples_rejected{0};
  std::atomic<std::uint64_t> obstacle_lists_received{0};
  std::atomic<std::int64_t> station_heard_utime{kNotMeasured};
  std::atomic<std::uint64_t> datagrams_over_source_rate{
      0};  // the receivers' count (note_datagrams_over_source_rate)  // us, receive time of the last station command
  // Receive-thread state: each stream's order and clock (the plant's sensors and obstacle lists,
  // every neighbour's states; the station's commands are the authentication's).
  StreamTracker sensor_order, obstacle_order;
  StreamClock sensor_clock, obstacle_clock;
  std::vector<StreamClock> neighbour_clocks;
  std::unique_ptr<std::atomic<std::int64_t>[]> neighbour_clock_ahead_us;  // published for telemetry
  pigeon_msgs::sensor_sample_t sensor_decode;
  pigeon_msgs::neighbour_state_t neighbour_decode;
  std::vector<pigeon_msgs::obstacle_list_t> obstacle_decodes;  // [count]: sized for count obstacles
  pigeon_msgs::command_t command_decode;
  SensorHandover sensor_staging;
  ObstacleHandover obstacle_staging;

  // Loop-thread state.
  VehicleModeLogic mode_logic;  // driven on CLOCK_MONOTONIC s
  double flight_time = 0.0;
  Vector4 motor_thrusts = Vector4::Zero();
  std::vector<HeardNeighbour> heard;
  std::vector<double> neighbour_ages;
  std::vector<ObstacleInput> obstacle_inputs;
  SensorHandover sensor_copy;
  ObstacleHandover obstacle_snapshot;
  HeardObstacleSurfaces obstacle_surfaces;  // over obstacle_snapshot
  std::int64_t estimated_sequence = -1;     // the last sample the state estimate took in
  double estimated_flight_time = 0.0;

  // Outgoing messages.
  std::string sensors_channel_name, motors_channel_name, telemetry_channel_name, loop_timing_channel_name;
  pigeon_msgs::motor_command_t motor_message{};
  pigeon_msgs::neighbour_state_t neighbour_message{};
  pigeon_msgs::controller_telemetry_t telemetry_message{};
  pigeon_msgs::loop_timing_t loop_timing_message{};
  pigeon_msgs::heartbeat_t heartbeat_message{};
  EncodedMessage motor_buffer, neighbour_buffer, telemetry_buffer, loop_timing_buffer, heartbeat_buffer;
  std::int64_t start_utime = 0;  // us, the first loop step's wall clock
  std::int64_t motor_sequence = 0, neighbour_sequence = 0, telemetry_sequence = 0, loop_timing_sequence = 0,
               heartbeat_sequence = 0;
  OutgoingMessages law_out, attitude_out, rate_out, status_out;
};

}  // namespace pigeon
