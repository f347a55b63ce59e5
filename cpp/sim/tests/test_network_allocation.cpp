// Proves that NetworkModel::broadcast and deliver never touch the heap after construction, with and
// without jitter, with losses, range cuts and overflowing links.
#include <cstdio>
#include <vector>

#include "allocation_counter.hpp"
#include "pigeon/network_model.hpp"
#include "test_network_support.hpp"
#include "test_support.hpp"

using namespace pigeon;

namespace {

long long allocations_in_a_run(const NetworkParameters& parameters, int per_link_bound) {
  const int vehicles = 12;
  NetworkModel network(parameters, vehicles, 77, per_link_bound);
  std::vector<Vector3> positions(vehicles);
  for (int vehicle = 0; vehicle < vehicles; ++vehicle) positions[vehicle] = Vector3(3.0 * vehicle, 0, 0);
  std::uint64_t received = 0;
  const long long before = pigeon_test::allocation_count();
  for (int round = 0; round < 500; ++round) {
    const double now = 0.05 * round;
    for (int sender = 0; sender < vehicles; ++sender) {
      NeighbourMessage message;
      message.sender = sender;
      message.sequence = static_cast<std::uint64_t>(round);
      message.send_time = now;
      network.broadcast(message, positions.data(), now);
    }
    network.deliver(now, [&received](int, const NeighbourMessage&) { ++received; });
  }
  const long long allocations = pigeon_test::allocation_count() - before;
  const NetworkCounters& counters = network.counters();
  std::printf(
      "latency %g jitter %g loss %g: %lld allocation(s); delivered %llu, lost %llu, out of range %llu, "
      "overflowed %llu\n",
      parameters.latency, parameters.jitter, parameters.loss_probability, allocations,
      static_cast<unsigned long long>(counters.delivered), static_cast<unsigned long long>(counters.lost),
      static_cast<unsigned long long>(counters.out_of_range), static_cast<unsigned long long>(counters.overflowed));
  CHECK(received == counters.delivered);
  return allocations;
}

}  // namespace

int main() {
  NetworkParameters ideal;
  CHECK(allocations_in_a_run(ideal, 8) == 0);

  const NetworkParameters lossy = pigeon_test::impaired_network();
  CHECK(allocations_in_a_run(lossy, 8) == 0);
  CHECK(allocations_in_a_run(lossy, 1) == 0);  // links overflow

  NetworkParameters delayed;
  delayed.latency = 0.12;
  CHECK(allocations_in_a_run(delayed, 2) == 0);
  return pigeon_test::test_exit_code();
}
