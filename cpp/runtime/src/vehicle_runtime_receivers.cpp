// One vehicle of the distributed runtime: what its receive threads take in (sensor samples,
// neighbour states, obstacle lists, commands), checked and handed to the loops.
#include "pigeon/vehicle_runtime.hpp"

#include "vehicle_runtime_implementation.hpp"

namespace pigeon {

void VehicleRuntime::receive_sensors(const void* data, int size, double receive_time,
                                     std::int64_t receive_utime) noexcept {
  Implementation& s = *implementation_;
  pigeon_msgs::sensor_sample_t& m = s.sensor_decode;
  const int decoded = decode_message(&m, data, size);
  // The plant's one stream (it never restarts within a flight), ordered among authentic samples only.
  const StreamOrder order = s.sensor_order.order(0, m.sequence);
  if (decoded < 0 || m.vehicle_id != s.id || !is_taken(order) || !std::isfinite(m.flight_time) ||
      !all_finite(m.position, 3) || !all_finite(m.velocity, 3) || !all_finite(m.roll_pitch_yaw, 3) ||
      !all_finite(m.body_rates, 3)) {
    s.sensor_samples_rejected.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  if (!s.authentication.accept_swarm_message(s.sensors_channel_name.c_str(), static_cast<const unsigned char*>(data),
                                             size, decoded, m.auth_tag_length, order, &s.sensor_clock, m.utime, 0,
                                             receive_utime)) {
    return;
  }
  s.sensor_order.take(0, m.sequence);
  SensorHandover& h = s.sensor_staging;
  h.sequence = m.sequence;
  h.utime = m.utime;
  h.receive_time = receive_time;
  h.flight_time = m.flight_time;
  h.flight_state = m.flight_state;
  for (int axis = 0; axis < 3; ++axis) {
    h.position[axis] = m.position[axis];
    h.velocity[axis] = m.velocity[axis];
    h.roll_pitch_yaw[axis] = m.roll_pitch_yaw[axis];
    h.body_rates[axis] = m.body_rates[axis];
  }
  s.sensors.store(h);
  s.sensor_samples_received.fetch_add(1, std::memory_order_relaxed);
}

void VehicleRuntime::receive_neighbour_state(const void* data, int size, std::int64_t receive_utime) noexcept {
  Implementation& s = *implementation_;
  pigeon_msgs::neighbour_state_t& m = s.neighbour_decode;
  const int decoded = decode_message(&m, data, size);
  if (decoded < 0 || m.auth_tag_length < 0 || m.auth_tag_length > 32) {
    s.table.count_malformed();
    return;
  }
  NeighbourReport report;
  report.sender_id = m.sender_id;
  report.sequence = m.sequence;
  report.sender_start_utime = m.sender_start_utime;
  report.utime = m.utime;
  report.flight_time = m.flight_time;
  report.in_formation = m.mode == pigeon_msgs::controller_telemetry_t::MODE_FORMATION;
  report.receive_utime = receive_utime;
  for (int axis = 0; axis < 3; ++axis) {
    report.position[axis] = m.position[axis];
    report.velocity[axis] = m.velocity[axis];
    report.roll_pitch_yaw[axis] = m.roll_pitch_yaw[axis];
  }
  // Cheap first (own echo, roster, finite, order in the sender's stream), then the tag and freshness.
  StreamOrder order = StreamOrder::Restarted;
  const NeighbourScreening screening = s.table.screen(report, &order);
  if (screening != NeighbourScreening::Accepted) {
    s.table.count(screening);
    return;
  }
  StreamClock& clock = s.neighbour_clocks[static_cast<std::size_t>(m.sender_id)];
  if (!s.authentication.accept_swarm_message(kNeighbourStateChannel, static_cast<const unsigned char*>(data), size,
                                             decoded, m.auth_tag_length, order, &clock, m.utime, m.sender_start_utime,
                                             receive_utime)) {
    return;
  }
  s.table.take(report, order);
  if (clock.measured())
    s.neighbour_clock_ahead_us[m.sender_id].store(clock.sender_ahead_us(), std::memory_order_relaxed);
}

void VehicleRuntime::receive_obstacles(const void* data, int size, double /*receive_time*/,
                                       std::int64_t receive_utime) noexcept {
  Implementation& s = *implementation_;
  const int count = encoded_entry_count(EncodedCount::ObstacleListObstacles, data, size);
  if (count < 0 || count > kRuntimeMaxObstacles) return;  // before decode() would size its arrays
  pigeon_msgs::obstacle_list_t& m = s.obstacle_decodes[static_cast<std::size_t>(count)];
  const int decoded = decode_message(&m, data, size);
  if (decoded < 0 || m.obstacle_count != count || !std::isfinite(m.flight_time)) return;
  // The plant's one stream; without authentication every list is taken (no order).
  const StreamOrder order = s.obstacle_order.order(0, m.sequence);
  if (!s.authentication.accept_swarm_message(kObstaclesChannel, static_cast<const unsigned char*>(data), size, decoded,
                                             m.auth_tag_length, order, &s.obstacle_clock, m.utime, 0, receive_utime)) {
    return;
  }
  s.obstacle_order.take(0, m.sequence);
  ObstacleHandover& h = s.obstacle_staging;
  h.count = 0;
  h.flight_time = m.flight_time;
  for (int k = 0; k < m.obstacle_count; ++k) {
    if (m.id[k] < 0 || m.id[k] >= kMaxTrackedObstacles || !all_finite(m.centre[k].data(), 3) ||
        !all_finite(m.velocity[k].data(), 3) || !std::isfinite(m.horizontal_radius[k]) ||
        m.horizontal_radius[k] < 0.0) {
      continue;  // one bad entry does not hide the others
    }
    const int slot = h.count++;
    h.id[slot] = m.id[k];
    h.radius[slot] = m.horizontal_radius[k];
    const ObstacleShape shape = m.is_quadrotor[k] != 0 || m.shape[k] == pigeon_msgs::obstacle_list_t::SHAPE_SPHERE
                                    ? ObstacleShape::Sphere
                                : m.shape[k] == pigeon_msgs::obstacle_list_t::SHAPE_BOX ? ObstacleShape::Box
                                                                                        : ObstacleShape::Cylinder;
    h.shape[slot] = static_cast<std::int8_t>(shape);
    h.shape_radius[slot] = m.radius[k];
    h.height[slot] = m.height[k];
    for (int axis = 0; axis < 3; ++axis) h.half_extents[slot][axis] = m.half_extents[k][axis];
    for (int axis = 0; axis < 3; ++axis) {
      h.centre[slot][axis] = m.centre[k][axis];
      h.velocity[slot][axis] = m.velocity[k][axis];
    }
  }
  s.obstacles.store(h);
  s.obstacle_lists_received.fetch_add(1, std::memory_order_relaxed);
}

void VehicleRuntime::receive_command(const void* data, int size, std::int64_t receive_utime,
                                     std::uint64_t source) noexcept {
  Implementation& s = *implementation_;
  pigeon_msgs::command_t& m = s.command_decode;
  const int decoded = decode_message(&m, data, size);
  // -2: the plant's STOP at the scenario's end. Authenticated, it is the launcher's to act on (it
  // then sends its own, signed), so a vehicle neither checks nor counts it; unauthenticated, it stops
  // the vehicle as any STOP does.
  if (decoded < 0 || (m.sender_id == -2 && s.authentication.enabled())) return;
  if (!s.authentication.accept_station_command(kCommandChannel, static_cast<const unsigned char*>(data), size, decoded,
                                               m.auth_kind, m.sender_id, m.utime, m.sender_start_utime, m.sequence,
                                               receive_utime, source)) {
    return;
  }
  if (m.sender_id == -1) s.station_heard_utime.store(receive_utime, std::memory_order_relaxed);
  if (m.command == pigeon_msgs::command_t::STOP) s.stop.store(true, std::memory_order_relaxed);
  if (m.command == pigeon_msgs::command_t::LAND && (m.target_id < 0 || m.target_id == s.id)) {
    s.land_requested.store(true, std::memory_order_relaxed);
  }
}

}  // namespace pigeon
