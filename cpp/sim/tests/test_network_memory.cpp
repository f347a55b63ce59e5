// NetworkModel's per-link tables (messages in flight, burst state: 3 bytes per ordered pair) are
// not written at construction, so a range-limited swarm pays in memory for the links it uses, not
// for N^2: building a network of 6000 vehicles (108 MB of tables) adds none of them, and flying
// rounds of a 10 m range over a grid at 3 m spacing, with bursts and latency, adds only the pages of
// the links in range.
#include <cstdio>
#include <fstream>
#include <vector>

#include "pigeon/network_model.hpp"
#include "test_support.hpp"

using namespace pigeon;

namespace {

// Resident memory of this process, MB (Linux); negative where it cannot be read.
double resident_megabytes() {
  std::ifstream statm("/proc/self/statm");
  long long total_pages = 0, resident_pages = -1;
  if (!(statm >> total_pages >> resident_pages)) return -1.0;
  return static_cast<double>(resident_pages) * 4096.0 / 1e6;
}

void test_tables_cost_the_links_in_range() {
  constexpr int kVehicles = 6000;
  constexpr int kColumns = 78;
  const double table_megabytes = 3.0 * kVehicles * kVehicles / 1e6;
  const double before = resident_megabytes();
  if (before < 0.0) {
    std::printf("no /proc/self/statm: not measured\n");
    return;
  }
  NetworkParameters parameters;
  parameters.range = 10.0;
  parameters.latency = 0.02;
  parameters.loss_probability = 0.05;
  parameters.burst_enter_probability = 0.1;
  parameters.burst_exit_probability = 0.5;
  NetworkModel network(parameters, kVehicles, 3);
  const double built = resident_megabytes() - before;
  std::vector<Vector3> positions(kVehicles);
  for (int k = 0; k < kVehicles; ++k) positions[k] = Vector3(3.0 * (k % kColumns), -3.0 * (k / kColumns), 2.0);
  network.update_positions(positions.data());
  std::vector<NeighbourMessage> messages(kVehicles);
  long long delivered = 0;
  for (int round = 0; round < 5; ++round) {
    const double now = 0.05 * round;
    for (int sender = 0; sender < kVehicles; ++sender) {
      messages[sender].sender = sender;
      messages[sender].sequence = static_cast<std::uint64_t>(round);
      messages[sender].send_time = now;
      network.broadcast(messages[sender], now);
    }
    network.deliver(now + 0.05, [&delivered](int, const NeighbourMessage&) { ++delivered; });
  }
  const double grown = resident_megabytes() - before;
  std::printf(
      "network of %d vehicles: tables %.0f MB; resident memory grew %.1f MB when built, %.1f MB after "
      "%lld deliveries\n",
      kVehicles, table_megabytes, built, grown, delivered);
  CHECK(delivered > 100000);
  // Built: the queues only (the tables' 108 MB were all written when they were vectors: 175 MB).
  CHECK(built < table_megabytes);
  // Flown: the pages of the band of links in range (each sender's row is 12 kB and 6 kB; its links
  // in range span under 1 kB of each).
  CHECK(grown - built < 0.75 * table_megabytes);
}

}  // namespace

int main() {
  test_tables_cost_the_links_in_range();
  return pigeon_test::test_exit_code();
}
