// The one ordering rule for a stream of numbered messages from a process that may restart: messages
// are ordered by (the sender's start time, sequence). A process begins its sequence again at 0 when
// it starts, with a later start time, so a later start is a new stream, not an old message.
// The neighbour table screens NEIGHBOUR_STATE with it, the plant MOTORS_<i>.
#pragma once

#include <cstdint>

namespace pigeon {

enum class StreamOrder {
  Later,      // same run, a later sequence: take it
  Restarted,  // a later start time: the sender restarted, take it and follow its new sequence
  Duplicate,  // same run, the same sequence as the last taken
  Older,      // same run with an earlier sequence, or from before the sender's restart
};

// Where the message (start_utime, sequence) stands against the last one taken from its sender.
constexpr StreamOrder stream_order(std::int64_t start_utime, std::int64_t sequence, std::int64_t last_start_utime,
                                   std::int64_t last_sequence) noexcept {
  if (start_utime > last_start_utime) return StreamOrder::Restarted;
  if (start_utime < last_start_utime) return StreamOrder::Older;
  if (sequence > last_sequence) return StreamOrder::Later;
  return sequence == last_sequence ? StreamOrder::Duplicate : StreamOrder::Older;
}

// Taken: the message begins or continues the newest stream.
constexpr bool is_taken(StreamOrder order) noexcept {
  return order == StreamOrder::Later || order == StreamOrder::Restarted;
}

}  // namespace pigeon
