// Out-of-line encode and decode of the runtime's generated LCM message types. LCM 1.3's
// lcm_coretypes.h (Debian 12) reads and writes doubles through int64_t pointers, which breaks C++
// strict aliasing: inlined into a function that also touches the fields, GCC -O2 reorders the two
// (seen here: a decoded motor command read back as zero thrusts). These functions live in their
// own translation unit, so every caller's field accesses are separated from the codec's byte
// accesses by a call the optimiser cannot see through. Use them instead of the generated
// encode()/decode(). Neither allocates for messages without variable-length arrays or strings
// (decode() of a string does).
#pragma once

namespace pigeon {

// Returns the bytes written, or < 0 when capacity is too small.
template <typename Message>
int encode_message(const Message& message, void* buffer, int capacity) noexcept;
// Returns the bytes read, or < 0 for a malformed or wrong-type payload.
template <typename Message>
int decode_message(Message* message, const void* buffer, int size) noexcept;

}  // namespace pigeon
