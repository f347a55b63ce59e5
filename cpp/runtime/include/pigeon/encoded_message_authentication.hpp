// Tagging and checking whole encoded messages of the authenticated channels (NEIGHBOUR_STATE,
// OBSTACLES, COMMAND) by channel name, for the tools that hold bytes rather than decoded messages:
// the launcher signing its commands, the spy and `log check --key-dir` verifying what they hear or
// read, and the attack tests forging traffic. No freshness check: that belongs to a live receiver
// (ReceiveAuthentication).
#pragma once

#include "pigeon/message_authentication.hpp"

namespace pigeon {

// NEIGHBOUR_STATE, OBSTACLES and COMMAND.
bool is_authenticated_channel(const char* channel) noexcept;

// Writes the message's tag in place: the swarm tag on NEIGHBOUR_STATE and OBSTACLES (whose
// auth_tag_length must already say 32), on COMMAND what its auth_kind asks (the station's signature
// or the swarm tag). False when the bytes do not decode as the channel's type, the kind is none or
// the keys lack the secret.
bool tag_encoded_message(const AuthenticationKeys& keys, const char* channel, unsigned char* data, int size) noexcept;

// Authentic, Unauthenticated (no tag, or not a message of the channel's current type) or BadTag.
AuthenticationVerdict verify_encoded_message(const AuthenticationKeys& keys, const char* channel,
                                             const unsigned char* data, int size) noexcept;

}  // namespace pigeon
