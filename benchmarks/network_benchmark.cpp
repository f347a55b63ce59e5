// Nanoseconds per message-link of NetworkModel (broadcast + deliver) for 10 and 1000 vehicles that
// all broadcast every 0.05 s (20 Hz): ideal links, fixed latency, jittered delay, and losses over a
// limited range. Prints one line of JSON per case.
#include <cmath>
#include <cstdio>
#include <vector>

#include "benchmark_timing.hpp"
#include "pigeon/network_model.hpp"

using namespace pigeon;

namespace {

void measure(const char* name, const NetworkParameters& parameters, int vehicles, int rounds) {
  NetworkModel network(parameters, vehicles, 2024);
  std::vector<Vector3> positions(static_cast<std::size_t>(vehicles));
  const int side = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(vehicles))));
  for (int k = 0; k < vehicles; ++k) positions[k] = Vector3(2.0 * (k % side), 2.0 * (k / side), 1.5);
  std::uint64_t delivered = 0;
  int round = 0;
  const auto one_round = [&](int) {
    const double now = 0.05 * round++;
    NeighbourMessage message;
    message.send_time = now;
    message.sequence = static_cast<std::uint64_t>(round);
    network.update_positions(positions.data());  // once per round, as the lockstep simulator does
    for (int sender = 0; sender < vehicles; ++sender) {
      message.sender = sender;
      message.state.position = positions[sender];
      network.broadcast(message, now);
    }
    network.deliver(now, [&delivered](int, const NeighbourMessage&) { ++delivered; });
  };
  for (int warm_up = 0; warm_up < 3; ++warm_up) one_round(0);  // touch the preallocated storage
  const auto timing = pigeon_benchmark::nanoseconds_per_call(rounds, 1, one_round);
  const double links = static_cast<double>(vehicles) * (vehicles - 1);
  const NetworkCounters& counters = network.counters();
  std::printf(
      "{\"benchmark\": \"network\", \"case\": \"%s\", \"vehicles\": %d, \"message_links_per_round\": %.0f, "
      "\"median_ns_per_message_link\": %.2f, \"best_ns_per_message_link\": %.2f, \"delivered_fraction\": %.3f}\n",
      name, vehicles, links, timing.median_ns / links, timing.best_ns / links,
      static_cast<double>(counters.delivered) / static_cast<double>(counters.sent));
}

}  // namespace

int main() {
  NetworkParameters ideal;
  NetworkParameters delayed;
  delayed.latency = 0.12;
  NetworkParameters jittered;
  jittered.latency = 0.03;
  jittered.jitter = 0.01;
  NetworkParameters lossy = jittered;
  lossy.loss_probability = 0.05;
  lossy.burst_enter_probability = 0.02;
  lossy.burst_exit_probability = 0.3;
  lossy.range = 30.0;
  for (const int vehicles : {10, 1000}) {
    const int rounds = vehicles > 100 ? 9 : 2001;
    measure("ideal", ideal, vehicles, rounds);
    measure("latency_0.12s", delayed, vehicles, rounds);
    measure("jitter_0.01s", jittered, vehicles, rounds);
    measure("lossy_range_30m", lossy, vehicles, rounds);
  }
  return 0;
}
