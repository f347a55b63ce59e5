// The explicit instantiations of encode_message/decode_message for every runtime message type;
// see lcm_codec.hpp for why they must stay out of line.
#include "pigeon/lcm_codec.hpp"

#include "pigeon_msgs/command_t.hpp"
#include "pigeon_msgs/controller_telemetry_t.hpp"
#include "pigeon_msgs/ground_truth_t.hpp"
#include "pigeon_msgs/heartbeat_t.hpp"
#include "pigeon_msgs/loop_timing_t.hpp"
#include "pigeon_msgs/motor_command_t.hpp"
#include "pigeon_msgs/neighbour_state_t.hpp"
#include "pigeon_msgs/obstacle_list_t.hpp"
#include "pigeon_msgs/sensor_sample_t.hpp"

namespace pigeon {

template <typename Message>
__attribute__((noinline)) int encode_message(const Message& message, void* buffer, int capacity) noexcept {
  return message.encode(buffer, 0, capacity);
}

template <typename Message>
__attribute__((noinline)) int decode_message(Message* message, const void* buffer, int size) noexcept {
  return message->decode(buffer, 0, size);
}

#define PIGEON_LCM_CODEC(Type)                                                                   \
  template int encode_message<pigeon_msgs::Type>(const pigeon_msgs::Type&, void*, int) noexcept; \
  template int decode_message<pigeon_msgs::Type>(pigeon_msgs::Type*, const void*, int) noexcept;

PIGEON_LCM_CODEC(command_t)
PIGEON_LCM_CODEC(controller_telemetry_t)
PIGEON_LCM_CODEC(ground_truth_t)
PIGEON_LCM_CODEC(heartbeat_t)
PIGEON_LCM_CODEC(loop_statistics_t)
PIGEON_LCM_CODEC(loop_timing_t)
PIGEON_LCM_CODEC(motor_command_t)
PIGEON_LCM_CODEC(neighbour_state_t)
PIGEON_LCM_CODEC(obstacle_list_t)
PIGEON_LCM_CODEC(sensor_sample_t)

}  // namespace pigeon
