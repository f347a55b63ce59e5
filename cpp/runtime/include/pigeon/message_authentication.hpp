// Authentication of the shared group's traffic (docs/security.md), with libsodium: NEIGHBOUR_STATE
// and OBSTACLES carry a keyed BLAKE2b-256 tag under the swarm key, COMMAND from the ground station
// an Ed25519 signature that only the station's secret key makes (the vehicles hold its public key),
// the plant's end-of-scenario STOP a swarm tag (taken by the launcher only). Every tag covers the
// channel name (with its terminating NUL) and every byte of the encoded message before the tag,
// which is the message's last field. Receivers also screen against replay: an authentic message
// must be fresh on the receiver's wall clock and its sender's start time must not lie ahead of it.
// Key files and their life cycle are in the key directory (load_authentication_keys). The receive
// path's calls neither allocate nor throw.
#pragma once

#include <atomic>
#include <cstdint>
#include <string>

namespace pigeon {

constexpr int kSwarmKeyBytes = 32;
constexpr int kSwarmTagBytes = 32;
constexpr int kStationPublicKeyBytes = 32;
constexpr int kStationSecretKeyBytes = 64;
constexpr int kStationSignatureBytes = 64;
constexpr int kCommandTagCapacity = 64;  // command_t.auth_tag

// The files of a key directory, each written 0600 and refused when group or others may read it.
constexpr const char* kSwarmKeyFile = "swarm.key";            // 32 random bytes
constexpr const char* kStationSecretKeyFile = "station.key";  // 64 bytes, libsodium's Ed25519 secret key
constexpr const char* kStationPublicKeyFile = "station.pub";  // 32 bytes

// What one process holds. The destructor wipes the bytes.
struct AuthenticationKeys {
  bool enabled = false;  // false: --no-auth, nothing is tagged and nothing is checked
  bool has_station_secret_key = false;
  unsigned char swarm_key[kSwarmKeyBytes] = {};
  unsigned char station_public_key[kStationPublicKeyBytes] = {};
  unsigned char station_secret_key[kStationSecretKeyBytes] = {};
  ~AuthenticationKeys();
};

// DIR/swarm.key and DIR/station.pub, and DIR/station.key when with_station_secret. Throws
// std::invalid_argument naming the file and what is wrong (never its content): missing, wrong
// size, or readable by group or others.
AuthenticationKeys load_authentication_keys(const std::string& directory, bool with_station_secret);
// A fresh swarm key and station key pair into directory (created 0700 if missing). Refuses (throws
// std::invalid_argument) to overwrite key files already there.
void write_new_authentication_keys(const std::string& directory);
// Only what a vehicle or the plant needs (swarm.key, station.pub) of keys into directory.
void write_vehicle_key_set(const AuthenticationKeys& keys, const std::string& directory);

// The wall-clock window an authentic message must fall in, on the receiver's clock.
struct FreshnessWindow {
  std::int64_t max_age_us = 2000000;   // older than this: a replay (or a link too slow to fly on)
  std::int64_t max_ahead_us = 500000;  // later than this: a forged or broken clock
};

enum class AuthenticationVerdict { Authentic, Unauthenticated, BadTag, Replay };
const char* authentication_verdict_name(AuthenticationVerdict verdict) noexcept;

// The tag of an encoded message whose last tag_capacity bytes are its tag field: written in place
// (a swarm tag fills the first 32 bytes, a signature all 64). False when size is too small or the
// keys lack the secret needed.
bool write_swarm_tag(const AuthenticationKeys& keys, const char* channel, unsigned char* data, int size,
                     int tag_capacity) noexcept;
bool write_station_signature(const AuthenticationKeys& keys, const char* channel, unsigned char* data,
                             int size) noexcept;
bool swarm_tag_valid(const AuthenticationKeys& keys, const char* channel, const unsigned char* data, int size,
                     int tag_capacity) noexcept;
bool station_signature_valid(const AuthenticationKeys& keys, const char* channel, const unsigned char* data,
                             int size) noexcept;

struct AuthenticationCounters {
  std::uint64_t unauthenticated = 0;
  std::uint64_t bad_tag = 0;
  std::uint64_t replay = 0;
};

// A receiver's screening of the shared group, one receive thread; counters readable from any.
class ReceiveAuthentication {
 public:
  explicit ReceiveAuthentication(const AuthenticationKeys& keys, FreshnessWindow window = FreshnessWindow());
  ~ReceiveAuthentication();
  ReceiveAuthentication(const ReceiveAuthentication&) = delete;
  ReceiveAuthentication& operator=(const ReceiveAuthentication&) = delete;
  bool enabled() const noexcept { return enabled_; }

  // NEIGHBOUR_STATE and OBSTACLES: data/size as received, decoded_size what the decoder read (the
  // tag must be the message's last bytes), declared_tag_length the message's auth_tag_length.
  // start_utime 0 for a sender without one. True: take it (always, when disabled).
  bool accept_swarm_message(const char* channel, const unsigned char* data, int size, int decoded_size,
                            int declared_tag_length, std::int64_t utime, std::int64_t start_utime,
                            std::int64_t receive_utime) noexcept;
  // COMMAND: signed by the ground station, fresh, and later (start time, sequence) than the last
  // command taken. True: act on it.
  bool accept_station_command(const char* channel, const unsigned char* data, int size, int decoded_size, int auth_kind,
                              std::int64_t utime, std::int64_t start_utime, std::int64_t sequence,
                              std::int64_t receive_utime) noexcept;
  // A replay the caller found (an authentic message not later than the last it took).
  void count_replay() noexcept { replay_.fetch_add(1, std::memory_order_relaxed); }
  AuthenticationCounters counters() const noexcept;

 private:
  bool count(AuthenticationVerdict verdict) noexcept;
  bool fresh(std::int64_t utime, std::int64_t start_utime, std::int64_t receive_utime) const noexcept;

  bool enabled_;
  unsigned char swarm_key_[kSwarmKeyBytes] = {};
  unsigned char station_public_key_[kStationPublicKeyBytes] = {};
  FreshnessWindow window_;
  std::int64_t last_command_start_utime_ = 0;
  std::int64_t last_command_sequence_ = -1;
  std::atomic<std::uint64_t> unauthenticated_{0}, bad_tag_{0}, replay_{0};
};

}  // namespace pigeon
