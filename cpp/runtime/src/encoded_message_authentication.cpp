// Tags of whole encoded messages by channel: decode to find the tag's kind, then the tag functions.
#include "pigeon/encoded_message_authentication.hpp"

#include <cstring>

#include "pigeon/lcm_codec.hpp"
#include "pigeon/lcm_transport.hpp"
#include "pigeon_msgs/command_t.hpp"
#include "pigeon_msgs/neighbour_state_t.hpp"
#include "pigeon_msgs/obstacle_list_t.hpp"

namespace pigeon {
namespace {

enum class TagKind { None, Swarm32, CommandSignature, CommandSwarm, Undecodable };

// Thread-local scratch: obstacle_list_t is about 9 kB, too large for every caller's stack.
TagKind tag_kind(const char* channel, const unsigned char* data, int size) noexcept {
  if (std::strcmp(channel, kNeighbourStateChannel) == 0) {
    static thread_local pigeon_msgs::neighbour_state_t message;
    if (decode_message(&message, data, size) != size) return TagKind::Undecodable;
    return message.auth_tag_length == 0 ? TagKind::None : TagKind::Swarm32;
  }
  if (std::strcmp(channel, kObstaclesChannel) == 0) {
    static thread_local pigeon_msgs::obstacle_list_t message;
    if (decode_message(&message, data, size) != size) return TagKind::Undecodable;
    return message.auth_tag_length == 0 ? TagKind::None : TagKind::Swarm32;
  }
  if (std::strcmp(channel, kCommandChannel) == 0) {
    static thread_local pigeon_msgs::command_t message;
    if (decode_message(&message, data, size) != size) return TagKind::Undecodable;
    if (message.auth_kind == pigeon_msgs::command_t::AUTH_STATION_SIGNATURE) return TagKind::CommandSignature;
    if (message.auth_kind == pigeon_msgs::command_t::AUTH_SWARM_MAC) return TagKind::CommandSwarm;
    return TagKind::None;
  }
  return TagKind::Undecodable;
}

}  // namespace

bool is_authenticated_channel(const char* channel) noexcept {
  return std::strcmp(channel, kNeighbourStateChannel) == 0 || std::strcmp(channel, kObstaclesChannel) == 0 ||
         std::strcmp(channel, kCommandChannel) == 0;
}

bool tag_encoded_message(const AuthenticationKeys& keys, const char* channel, unsigned char* data, int size) noexcept {
  switch (tag_kind(channel, data, size)) {
    case TagKind::Swarm32: return write_swarm_tag(keys, channel, data, size, kSwarmTagBytes);
    case TagKind::CommandSignature: return write_station_signature(keys, channel, data, size);
    case TagKind::CommandSwarm: return write_swarm_tag(keys, channel, data, size, kCommandTagCapacity);
    case TagKind::None:
    case TagKind::Undecodable: return false;
  }
  return false;
}

AuthenticationVerdict verify_encoded_message(const AuthenticationKeys& keys, const char* channel,
                                             const unsigned char* data, int size) noexcept {
  bool valid = false;
  switch (tag_kind(channel, data, size)) {
    case TagKind::Swarm32: valid = swarm_tag_valid(keys, channel, data, size, kSwarmTagBytes); break;
    case TagKind::CommandSignature: valid = station_signature_valid(keys, channel, data, size); break;
    case TagKind::CommandSwarm: valid = swarm_tag_valid(keys, channel, data, size, kCommandTagCapacity); break;
    case TagKind::None:
    case TagKind::Undecodable: return AuthenticationVerdict::Unauthenticated;
  }
  return valid ? AuthenticationVerdict::Authentic : AuthenticationVerdict::BadTag;
}

}  // namespace pigeon
