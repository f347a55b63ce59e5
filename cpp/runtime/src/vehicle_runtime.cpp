// One vehicle of the distributed runtime: the loop bodies driving the mode logic, and the messages
// they send (what it receives: vehicle_runtime_receivers.cpp).
#include "pigeon/vehicle_runtime.hpp"

#include "vehicle_runtime_implementation.hpp"

namespace pigeon {

VehicleRuntime::VehicleRuntime(const SimulationConfig& config, int vehicle_id, const VehicleSafetyParameters& safety,
                               const AuthenticationKeys& keys)
    : implementation_(new Implementation(config, vehicle_id, safety, keys)) {}

VehicleRuntime::~VehicleRuntime() = default;

const OutgoingMessages& VehicleRuntime::law_step(const RuntimeTime& now) noexcept {
  Implementation& s = *implementation_;
  s.law_out.clear();
  s.note_start(now);
  const SensorHandover& sensors = s.latest_sensors();
  const bool have_sensors = sensors.sequence >= 0;
  const bool fresh = s.mode_logic.sensors_fresh();
  const double clock = s.flight_clock(sensors, now.monotonic);
  const SensorSample sample = s.to_sample(sensors);
  const KinematicState& estimate = s.state_estimate(sensors);

  const int heard_count = s.table.fill_heard(clock, s.heard.data(), s.neighbour_ages.data());
  const int obstacle_count = s.fill_obstacle_inputs(clock);

  const VehicleModeSetpoint setpoint = s.mode_logic.law_setpoint(
      s.formation.reference(s.id, clock), s.formation.reference_acceleration(s.id, clock), now.monotonic);
  const KinematicState& reference = setpoint.reference;
  if (s.mode_logic.flies_closed_loop()) {
    VehicleStackInputs inputs;
    inputs.now = clock;
    inputs.sample = &sample;
    inputs.formation = &s.formation;
    inputs.own_reference = reference;
    inputs.reference_acceleration = setpoint.reference_acceleration;
    // Holding or landing, the vehicle leaves the formation: only avoidance remains of the neighbours.
    inputs.follows_formation = setpoint.follows_formation;
    inputs.heard = s.heard.data();
    inputs.heard_count = heard_count;
    inputs.obstacles = s.obstacle_inputs.data();
    inputs.obstacle_count = obstacle_count;
    inputs.surfaces = &s.obstacle_surfaces;
    s.stack.law_step(inputs);
  }

  if (have_sensors) {
    pigeon_msgs::neighbour_state_t& n = s.neighbour_message;
    n.utime =
        now.utime - static_cast<std::int64_t>(std::llround(std::max(0.0, now.monotonic - sensors.receive_time) * 1e6));
    n.sequence = s.neighbour_sequence++;
    n.sender_start_utime = s.start_utime;
    n.flight_time = sensors.flight_time;
    for (int axis = 0; axis < 3; ++axis) {
      n.position[axis] = estimate.position[axis];  // what the vehicle believes, as a real one sends
      n.velocity[axis] = estimate.velocity[axis];
      n.roll_pitch_yaw[axis] = sensors.roll_pitch_yaw[axis];
    }
    n.mode = static_cast<std::int8_t>(s.mode_logic.mode());
    n.auth_tag_length = s.keys.enabled ? kSwarmTagBytes : 0;
    if (s.neighbour_buffer.encode_tagged(n, s.keys, kNeighbourStateChannel))
      s.neighbour_buffer.add_to(&s.law_out, kSharedEndpoint, kNeighbourStateChannel);
  }
  s.fill_telemetry(now, sensors, fresh, reference, obstacle_count, sample);
  if (s.telemetry_buffer.encode_tagged(s.telemetry_message, s.keys, s.telemetry_channel_name.c_str())) {
    s.telemetry_buffer.add_to(&s.law_out, kMonitorEndpoint, s.telemetry_channel_name.c_str());
  }
  return s.law_out;
}

const OutgoingMessages& VehicleRuntime::attitude_step(const RuntimeTime&) noexcept {
  Implementation& s = *implementation_;
  s.attitude_out.clear();
  const SensorHandover& sensors = s.latest_sensors();
  if (s.mode_logic.flies_closed_loop()) s.stack.attitude_step(s.to_sample(sensors), 1.0 / kAttitudeLoopHz);
  return s.attitude_out;
}

const OutgoingMessages& VehicleRuntime::rate_step(const RuntimeTime& now) noexcept {
  Implementation& s = *implementation_;
  s.rate_out.clear();
  const SensorHandover& sensors = s.latest_sensors();
  s.flight_clock(sensors, now.monotonic);
  s.state_estimate(sensors);
  VehicleModeInputs mode_inputs;
  mode_inputs.time = now.monotonic;
  mode_inputs.sensor_sequence = sensors.sequence;
  mode_inputs.sensor_position = to_vector(sensors.position);
  mode_inputs.plant_flying = sensors.flight_state == pigeon_msgs::sensor_sample_t::FLIGHT_FLYING;
  mode_inputs.land_commanded = s.land_requested.load(std::memory_order_relaxed);
  mode_inputs.station_silence = s.station_silence(now);
  mode_inputs.sensor_velocity = to_vector(sensors.velocity);
  mode_inputs.collective_thrust_fraction = s.stack.cascade().attitude_setpoint().collective_thrust / s.weight;
  const VehicleModeOutput mode_output = s.mode_logic.update(mode_inputs);
  if (mode_output.entered_formation) s.stack.reset(s.yaw_hold, s.initial_direction);

  switch (mode_output.motors) {
    case VehicleMotorDemand::WaitingHover:
      s.stack.reset_cascade(s.yaw_hold);
      s.motor_thrusts = Vector4::Constant(s.hover_thrust);
      break;
    case VehicleMotorDemand::Off: s.motor_thrusts = Vector4::Zero(); break;
    case VehicleMotorDemand::ClosedLoop:
      s.motor_thrusts = s.stack.rate_step(s.to_sample(sensors), 1.0 / kRateLoopHz);
      break;
    // Blind: no attitude to close a loop on. Equal thrusts, no torque.
    case VehicleMotorDemand::BlindHover: s.motor_thrusts = Vector4::Constant(s.hover_thrust); break;
    case VehicleMotorDemand::BlindDescent: s.motor_thrusts = Vector4::Constant(s.descent_thrust); break;
  }
  s.note_start(now);
  pigeon_msgs::motor_command_t& m = s.motor_message;
  m.utime = now.utime;
  m.sender_start_utime = s.start_utime;
  m.sequence = s.motor_sequence++;
  m.sensor_sequence = sensors.sequence;
  for (int motor = 0; motor < 4; ++motor) m.thrust[motor] = s.motor_thrusts[motor];
  m.mode = static_cast<std::int8_t>(mode_output.mode);
  m.auth_tag_length = s.keys.enabled ? kSwarmTagBytes : 0;
  if (s.motor_buffer.encode_tagged(m, s.keys, s.motors_channel_name.c_str()))
    s.motor_buffer.add_to(&s.rate_out, kVehicleEndpoint, s.motors_channel_name.c_str());
  return s.rate_out;
}

const OutgoingMessages& VehicleRuntime::status_step(const RuntimeTime& now, const LoopTiming* const* loops,
                                                    int loop_count, const RealtimeStatus& realtime,
                                                    bool stopping) noexcept {
  Implementation& s = *implementation_;
  s.status_out.clear();
  pigeon_msgs::loop_timing_t& timing = s.loop_timing_message;
  timing.utime = now.utime;
  timing.sequence = s.loop_timing_sequence++;
  const int count = std::min(loop_count, 3);
  for (int k = 0; k < count; ++k) fill_loop_statistics(*loops[k], &timing.loops[k]);
  timing.auth_tag_length = s.keys.enabled ? kSwarmTagBytes : 0;
  if (s.loop_timing_buffer.encode_tagged(timing, s.keys, s.loop_timing_channel_name.c_str())) {
    s.loop_timing_buffer.add_to(&s.status_out, kMonitorEndpoint, s.loop_timing_channel_name.c_str());
  }
  pigeon_msgs::heartbeat_t& heartbeat = s.heartbeat_message;
  heartbeat.utime = now.utime;
  heartbeat.sequence = s.heartbeat_sequence++;
  heartbeat.state = stopping || s.stop.load(std::memory_order_relaxed)
                        ? pigeon_msgs::heartbeat_t::STATE_STOPPING
                        : (s.mode_logic.mode() == VehicleMode::Waiting ? pigeon_msgs::heartbeat_t::STATE_STARTING
                                                                       : pigeon_msgs::heartbeat_t::STATE_RUNNING);
  heartbeat.mode = static_cast<std::int8_t>(s.mode_logic.mode());
  heartbeat.flight_time = s.flight_time;
  fill_realtime_status(realtime, &heartbeat);
  heartbeat.auth_tag_length = s.keys.enabled ? kSwarmTagBytes : 0;
  if (s.heartbeat_buffer.encode_tagged(heartbeat, s.keys, kHeartbeatChannel))
    s.heartbeat_buffer.add_to(&s.status_out, kMonitorEndpoint, kHeartbeatChannel);
  return s.status_out;
}

int VehicleRuntime::vehicle_id() const noexcept { return implementation_->id; }
bool VehicleRuntime::stop_requested() const noexcept { return implementation_->stop.load(std::memory_order_relaxed); }
VehicleMode VehicleRuntime::mode() const noexcept { return implementation_->mode_logic.mode(); }
double VehicleRuntime::flight_time() const noexcept { return implementation_->flight_time; }
const LawOutput& VehicleRuntime::last_law_output() const noexcept { return implementation_->stack.controller_output(); }
const Vector4& VehicleRuntime::last_motor_thrusts() const noexcept { return implementation_->motor_thrusts; }
const NeighbourTable& VehicleRuntime::neighbours() const noexcept { return implementation_->table; }
std::uint64_t VehicleRuntime::sensor_samples_rejected() const noexcept {
  return implementation_->sensor_samples_rejected.load(std::memory_order_relaxed);
}
AuthenticationCounters VehicleRuntime::authentication_counters() const noexcept {
  return implementation_->authentication.counters();
}
std::uint64_t VehicleRuntime::sensor_silence_episodes() const noexcept {
  return implementation_->mode_logic.sensor_silence_episodes();
}
std::uint64_t VehicleRuntime::failsafe_recoveries() const noexcept {
  return implementation_->mode_logic.failsafe_recoveries();
}
void VehicleRuntime::note_datagrams_over_source_rate(std::uint64_t total) noexcept {
  implementation_->datagrams_over_source_rate.store(total, std::memory_order_relaxed);
}
std::uint64_t VehicleRuntime::station_silence_episodes() const noexcept {
  return implementation_->mode_logic.station_silence_episodes();
}

}  // namespace pigeon
