// Thread CPU time of the runtime's message authentication (docs/security.md): the swarm tag of one
// NEIGHBOUR_STATE (verify, write), a vehicle's whole receive of one with and without keys (decode,
// verify, freshness, neighbour table), and the ground station's Ed25519 signature of one COMMAND
// (verify, sign). Prints one line of JSON per case.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "benchmark_timing.hpp"
#include "pigeon/encoded_message_authentication.hpp"
#include "pigeon/lcm_codec.hpp"
#include "pigeon/lcm_transport.hpp"
#include "pigeon/vehicle_runtime.hpp"
#include "pigeon_msgs/command_t.hpp"
#include "pigeon_msgs/neighbour_state_t.hpp"

using namespace pigeon;

namespace {

constexpr std::int64_t kNow = 1700000000000000LL;

template <typename Message>
std::vector<unsigned char> encoded(const Message& message) {
  std::vector<unsigned char> bytes(static_cast<std::size_t>(message.getEncodedSize()));
  encode_message(message, bytes.data(), static_cast<int>(bytes.size()));
  return bytes;
}

void report(const char* name, const pigeon_benchmark::Timing& timing, int bytes) {
  std::printf(
      "{\"benchmark\": \"authentication\", \"case\": \"%s\", \"bytes\": %d, \"median_ns\": %.1f, \"best_ns\": %.1f}\n",
      name, bytes, timing.median_ns, timing.best_ns);
}

SimulationConfig two_vehicles() {
  SimulationConfig config;
  config.vehicle_count = 2;
  config.formation.offsets = {Vector3(0.0, 0.0, 0.0), Vector3(2.0, 0.0, 0.0)};
  config.initial_positions = {Vector3(0.0, 0.0, 2.0), Vector3(2.0, 0.0, 2.0)};
  config.edges = {{0, 1}, {1, 0}};
  config.duration = 10.0;
  return config;
}

}  // namespace

int main() {
  char pattern[] = "/tmp/pigeon-authentication-benchmark-XXXXXX";
  const std::string directory = std::string(mkdtemp(pattern)) + "/keys";
  write_new_authentication_keys(directory);
  const AuthenticationKeys keys = load_authentication_keys(directory, true);
  const AuthenticationKeys none;

  pigeon_msgs::neighbour_state_t state{};
  state.sender_id = 1;
  state.utime = kNow;
  state.sender_start_utime = kNow - 1000000;
  state.auth_tag_length = kSwarmTagBytes;
  std::vector<unsigned char> tagged = encoded(state);
  tag_encoded_message(keys, kNeighbourStateChannel, tagged.data(), static_cast<int>(tagged.size()));
  state.auth_tag_length = 0;
  const std::vector<unsigned char> plain = encoded(state);
  const int size = static_cast<int>(tagged.size());
  volatile int sink = 0;

  report("swarm tag verify, NEIGHBOUR_STATE",
         pigeon_benchmark::nanoseconds_per_call(
             50, 2000,
             [&](int) {
               sink += swarm_tag_valid(keys, kNeighbourStateChannel, tagged.data(), size, kSwarmTagBytes) ? 1 : 0;
             }),
         size);
  std::vector<unsigned char> scratch = tagged;
  report("swarm tag write, NEIGHBOUR_STATE",
         pigeon_benchmark::nanoseconds_per_call(
             50, 2000,
             [&](int) {
               sink += write_swarm_tag(keys, kNeighbourStateChannel, scratch.data(), size, kSwarmTagBytes) ? 1 : 0;
             }),
         size);
  // The same message again and again: after the first it is a duplicate, so the table's work is the
  // same with and without keys and the difference is the authentication.
  VehicleRuntime with_keys(two_vehicles(), 0, VehicleSafetyParameters(), keys);
  VehicleRuntime without_keys(two_vehicles(), 0, VehicleSafetyParameters(), none);
  report("receive NEIGHBOUR_STATE, authenticated",
         pigeon_benchmark::nanoseconds_per_call(
             50, 2000, [&](int) { with_keys.receive_neighbour_state(tagged.data(), size, kNow); }),
         size);
  report("receive NEIGHBOUR_STATE, unauthenticated",
         pigeon_benchmark::nanoseconds_per_call(
             50, 2000,
             [&](int) { without_keys.receive_neighbour_state(plain.data(), static_cast<int>(plain.size()), kNow); }),
         static_cast<int>(plain.size()));

  pigeon_msgs::command_t command{};
  command.command = pigeon_msgs::command_t::LAND;
  command.sender_id = -1;
  command.version = 2;
  command.auth_kind = pigeon_msgs::command_t::AUTH_STATION_SIGNATURE;
  std::vector<unsigned char> signed_command = encoded(command);
  const int command_size = static_cast<int>(signed_command.size());
  report("station signature sign, COMMAND",
         pigeon_benchmark::nanoseconds_per_call(
             20, 50,
             [&](int) {
               sink += write_station_signature(keys, kCommandChannel, signed_command.data(), command_size) ? 1 : 0;
             }),
         command_size);
  report("station signature verify, COMMAND",
         pigeon_benchmark::nanoseconds_per_call(
             20, 50,
             [&](int) {
               sink += station_signature_valid(keys, kCommandChannel, signed_command.data(), command_size) ? 1 : 0;
             }),
         command_size);
  return sink > 0 ? 0 : 1;
}
