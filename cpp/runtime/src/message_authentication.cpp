// Tags, signatures, key files and the receivers' screening of the shared group; libsodium does the
// cryptography (crypto_generichash for the swarm tag, crypto_sign for the station's signatures,
// crypto_verify_32 for a constant-time tag comparison).
#include "pigeon/message_authentication.hpp"

#include <fcntl.h>
#include <sodium.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "pigeon/stream_order.hpp"

namespace pigeon {
namespace {

// The signed bytes (channel, NUL, message before the tag) are copied into one buffer: Ed25519 signs
// one message. Commands are about 100 bytes.
constexpr int kMaxSignedBytes = 512;

void initialise_sodium() {
  if (sodium_init() < 0) throw std::runtime_error("libsodium: cannot be initialised");
}

std::string key_path(const std::string& directory, const char* file) { return directory + "/" + file; }

void read_key_file(const std::string& directory, const char* file, unsigned char* out, int size) {
  const std::string path = key_path(directory, file);
  struct stat status {};
  if (stat(path.c_str(), &status) != 0) throw std::invalid_argument(path + ": key file missing");
  if ((status.st_mode & 077) != 0) {
    char mode[8];
    std::snprintf(mode, sizeof mode, "%04o", static_cast<unsigned>(status.st_mode & 07777));
    throw std::invalid_argument(path + ": mode " + mode +
                                ": key files must not be readable by group or others (chmod 600)");
  }
  std::FILE* stream = std::fopen(path.c_str(), "rb");
  if (stream == nullptr) throw std::invalid_argument(path + ": cannot be read");
  const std::size_t read = std::fread(out, 1, static_cast<std::size_t>(size), stream);
  const bool longer = std::fgetc(stream) != EOF;
  std::fclose(stream);
  if (read != static_cast<std::size_t>(size) || longer) {
    sodium_memzero(out, static_cast<std::size_t>(size));
    throw std::invalid_argument(path + ": expected exactly " + std::to_string(size) + " bytes");
  }
}

void write_key_file(const std::string& directory, const char* file, const unsigned char* data, int size) {
  const std::string path = key_path(directory, file);
  // O_EXCL: never overwrite, never follow a planted link; 0600 from the start.
  const int descriptor = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0600);
  if (descriptor < 0)
    throw std::invalid_argument(path + ": cannot be created (it exists, or the folder is not writable)");
  const ssize_t written = ::write(descriptor, data, static_cast<std::size_t>(size));
  ::close(descriptor);
  if (written != size) throw std::invalid_argument(path + ": could not be written whole");
}

void make_private_directory(const std::string& directory) {
  if (::mkdir(directory.c_str(), 0700) != 0 && errno != EEXIST)
    throw std::invalid_argument(directory + ": cannot create the key directory");
}

// channel, NUL, data[0 .. covered) into buffer; the count, or -1 when it does not fit.
int signed_bytes(const char* channel, const unsigned char* data, int covered, unsigned char* buffer) noexcept {
  const std::size_t channel_bytes = std::strlen(channel) + 1;
  if (covered < 0 || channel_bytes + static_cast<std::size_t>(covered) > static_cast<std::size_t>(kMaxSignedBytes))
    return -1;
  std::memcpy(buffer, channel, channel_bytes);
  std::memcpy(buffer + channel_bytes, data, static_cast<std::size_t>(covered));
  return static_cast<int>(channel_bytes) + covered;
}

void swarm_tag(const unsigned char* key, const char* channel, const unsigned char* data, int covered,
               unsigned char* tag) noexcept {
  crypto_generichash_state state;
  crypto_generichash_init(&state, key, kSwarmKeyBytes, kSwarmTagBytes);
  crypto_generichash_update(&state, reinterpret_cast<const unsigned char*>(channel), std::strlen(channel) + 1);
  crypto_generichash_update(&state, data, static_cast<unsigned long long>(covered));
  crypto_generichash_final(&state, tag, kSwarmTagBytes);
}

}  // namespace

AuthenticationKeys::~AuthenticationKeys() {
  sodium_memzero(swarm_key, sizeof swarm_key);
  sodium_memzero(station_secret_key, sizeof station_secret_key);
}

AuthenticationKeys load_authentication_keys(const std::string& directory, bool with_station_secret) {
  initialise_sodium();
  AuthenticationKeys keys;
  read_key_file(directory, kSwarmKeyFile, keys.swarm_key, kSwarmKeyBytes);
  read_key_file(directory, kStationPublicKeyFile, keys.station_public_key, kStationPublicKeyBytes);
  if (with_station_secret) {
    read_key_file(directory, kStationSecretKeyFile, keys.station_secret_key, kStationSecretKeyBytes);
    keys.has_station_secret_key = true;
    unsigned char derived[kStationPublicKeyBytes];
    crypto_sign_ed25519_sk_to_pk(derived, keys.station_secret_key);
    if (sodium_memcmp(derived, keys.station_public_key, kStationPublicKeyBytes) != 0)
      throw std::invalid_argument(key_path(directory, kStationPublicKeyFile) + ": not the public key of " +
                                  key_path(directory, kStationSecretKeyFile));
  }
  keys.enabled = true;
  return keys;
}

void write_new_authentication_keys(const std::string& directory) {
  initialise_sodium();
  make_private_directory(directory);
  AuthenticationKeys keys;
  crypto_generichash_keygen(keys.swarm_key);
  crypto_sign_keypair(keys.station_public_key, keys.station_secret_key);
  for (const char* file : {kSwarmKeyFile, kStationSecretKeyFile, kStationPublicKeyFile}) {
    if (::access(key_path(directory, file).c_str(), F_OK) == 0)
      throw std::invalid_argument(key_path(directory, file) + ": exists; refusing to overwrite keys");
  }
  write_key_file(directory, kSwarmKeyFile, keys.swarm_key, kSwarmKeyBytes);
  write_key_file(directory, kStationSecretKeyFile, keys.station_secret_key, kStationSecretKeyBytes);
  write_key_file(directory, kStationPublicKeyFile, keys.station_public_key, kStationPublicKeyBytes);
}

void write_vehicle_key_set(const AuthenticationKeys& keys, const std::string& directory) {
  make_private_directory(directory);
  write_key_file(directory, kSwarmKeyFile, keys.swarm_key, kSwarmKeyBytes);
  write_key_file(directory, kStationPublicKeyFile, keys.station_public_key, kStationPublicKeyBytes);
}

const char* authentication_verdict_name(AuthenticationVerdict verdict) noexcept {
  switch (verdict) {
    case AuthenticationVerdict::Authentic: return "authentic";
    case AuthenticationVerdict::Unauthenticated: return "unauthenticated";
    case AuthenticationVerdict::BadTag: return "bad tag";
    case AuthenticationVerdict::Replay: return "replay";
  }
  return "unknown";
}

bool write_swarm_tag(const AuthenticationKeys& keys, const char* channel, unsigned char* data, int size,
                     int tag_capacity) noexcept {
  if (!keys.enabled || tag_capacity < kSwarmTagBytes || size < tag_capacity) return false;
  unsigned char* tag = data + (size - tag_capacity);
  std::memset(tag, 0, static_cast<std::size_t>(tag_capacity));
  swarm_tag(keys.swarm_key, channel, data, size - tag_capacity, tag);
  return true;
}

bool swarm_tag_valid(const AuthenticationKeys& keys, const char* channel, const unsigned char* data, int size,
                     int tag_capacity) noexcept {
  if (tag_capacity < kSwarmTagBytes || size < tag_capacity) return false;
  unsigned char expected[kSwarmTagBytes];
  swarm_tag(keys.swarm_key, channel, data, size - tag_capacity, expected);
  return crypto_verify_32(expected, data + (size - tag_capacity)) == 0;
}

bool write_station_signature(const AuthenticationKeys& keys, const char* channel, unsigned char* data,
                             int size) noexcept {
  if (!keys.enabled || !keys.has_station_secret_key || size < kCommandTagCapacity) return false;
  unsigned char message[kMaxSignedBytes];
  const int length = signed_bytes(channel, data, size - kCommandTagCapacity, message);
  if (length < 0) return false;
  return crypto_sign_detached(data + (size - kCommandTagCapacity), nullptr, message,
                              static_cast<unsigned long long>(length), keys.station_secret_key) == 0;
}

bool station_signature_valid(const AuthenticationKeys& keys, const char* channel, const unsigned char* data,
                             int size) noexcept {
  if (size < kCommandTagCapacity) return false;
  unsigned char message[kMaxSignedBytes];
  const int length = signed_bytes(channel, data, size - kCommandTagCapacity, message);
  if (length < 0) return false;
  return crypto_sign_verify_detached(data + (size - kCommandTagCapacity), message,
                                     static_cast<unsigned long long>(length), keys.station_public_key) == 0;
}

ReceiveAuthentication::ReceiveAuthentication(const AuthenticationKeys& keys, FreshnessWindow window)
    : enabled_(keys.enabled), window_(window) {
  if (enabled_) initialise_sodium();
  std::memcpy(swarm_key_, keys.swarm_key, sizeof swarm_key_);
  std::memcpy(station_public_key_, keys.station_public_key, sizeof station_public_key_);
}

ReceiveAuthentication::~ReceiveAuthentication() { sodium_memzero(swarm_key_, sizeof swarm_key_); }

bool ReceiveAuthentication::count(AuthenticationVerdict verdict) noexcept {
  switch (verdict) {
    case AuthenticationVerdict::Authentic: return true;
    case AuthenticationVerdict::Unauthenticated: unauthenticated_.fetch_add(1, std::memory_order_relaxed); break;
    case AuthenticationVerdict::BadTag: bad_tag_.fetch_add(1, std::memory_order_relaxed); break;
    case AuthenticationVerdict::Replay: replay_.fetch_add(1, std::memory_order_relaxed); break;
  }
  return false;
}

// Fresh on the receiver's clock, and a start time (0: none) not ahead of the receiver's clock nor
// of the message by more than the window allows: a vehicle's first message may carry a sensor sample
// from just before its first loop step (its start), but a "restart" dated in the future is no start.
bool ReceiveAuthentication::fresh(std::int64_t utime, std::int64_t start_utime,
                                  std::int64_t receive_utime) const noexcept {
  if (utime < receive_utime - window_.max_age_us || utime > receive_utime + window_.max_ahead_us) return false;
  return start_utime <= utime + window_.max_ahead_us && start_utime <= receive_utime + window_.max_ahead_us;
}

bool ReceiveAuthentication::accept_swarm_message(const char* channel, const unsigned char* data, int size,
                                                 int decoded_size, int declared_tag_length, std::int64_t utime,
                                                 std::int64_t start_utime, std::int64_t receive_utime) noexcept {
  if (!enabled_) return true;
  if (declared_tag_length == 0) return count(AuthenticationVerdict::Unauthenticated);
  if (declared_tag_length != kSwarmTagBytes || decoded_size != size || size < kSwarmTagBytes)
    return count(AuthenticationVerdict::BadTag);
  unsigned char expected[kSwarmTagBytes];
  swarm_tag(swarm_key_, channel, data, size - kSwarmTagBytes, expected);
  if (crypto_verify_32(expected, data + (size - kSwarmTagBytes)) != 0) return count(AuthenticationVerdict::BadTag);
  if (!fresh(utime, start_utime, receive_utime)) return count(AuthenticationVerdict::Replay);
  return true;
}

bool ReceiveAuthentication::accept_station_command(const char* channel, const unsigned char* data, int size,
                                                   int decoded_size, int auth_kind, std::int64_t utime,
                                                   std::int64_t start_utime, std::int64_t sequence,
                                                   std::int64_t receive_utime) noexcept {
  if (!enabled_) return true;
  constexpr int kStationSignature = 1;  // command_t.AUTH_STATION_SIGNATURE
  if (auth_kind != kStationSignature) return count(AuthenticationVerdict::Unauthenticated);
  if (decoded_size != size || size < kCommandTagCapacity) return count(AuthenticationVerdict::BadTag);
  unsigned char message[kMaxSignedBytes];
  const int length = signed_bytes(channel, data, size - kCommandTagCapacity, message);
  if (length < 0 || crypto_sign_verify_detached(data + (size - kCommandTagCapacity), message,
                                                static_cast<unsigned long long>(length), station_public_key_) != 0)
    return count(AuthenticationVerdict::BadTag);
  if (!fresh(utime, start_utime, receive_utime) ||
      !is_taken(stream_order(start_utime, sequence, last_command_start_utime_, last_command_sequence_)))
    return count(AuthenticationVerdict::Replay);
  last_command_start_utime_ = start_utime;
  last_command_sequence_ = sequence;
  return true;
}

AuthenticationCounters ReceiveAuthentication::counters() const noexcept {
  AuthenticationCounters counters;
  counters.unauthenticated = unauthenticated_.load(std::memory_order_relaxed);
  counters.bad_tag = bad_tag_.load(std::memory_order_relaxed);
  counters.replay = replay_.load(std::memory_order_relaxed);
  return counters;
}

}  // namespace pigeon
