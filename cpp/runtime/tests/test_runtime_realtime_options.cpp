// The real-time options of the runtime's executables: what the command line asks for, and the CPU
// latency request read back from the kernel while the process holds it.
#include <fcntl.h>
#include <unistd.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "pigeon/realtime_options.hpp"
#include "pigeon/runtime_process.hpp"
#include "test_support.hpp"

using namespace pigeon;

namespace {

RealtimeOptions options_of(std::vector<std::string> arguments) {
  arguments.insert(arguments.begin(), "pigeon-vehicle-node");
  std::vector<char*> argv;
  for (std::string& argument : arguments) argv.push_back(&argument[0]);
  const CommandLine command_line(static_cast<int>(argv.size()), argv.data(), {"sched-fifo", "cpu", "cpu-dma-latency"},
                                 {"realtime", "mlockall"});
  return realtime_options_from(command_line);
}

void the_command_line_asks_for_the_options() {
  const RealtimeOptions plain = options_of({});
  CHECK(plain.sched_fifo_priority == 0 && !plain.lock_memory && plain.cpu == -1 && plain.cpu_dma_latency_us == -1);
  const RealtimeOptions realtime = options_of({"--realtime"});
  CHECK(realtime.sched_fifo_priority == kDefaultRealtimePriority && realtime.lock_memory);
  CHECK(realtime.cpu_dma_latency_us == 0);
  const RealtimeOptions finer = options_of({"--realtime", "--cpu-dma-latency", "20", "--sched-fifo", "60"});
  CHECK(finer.cpu_dma_latency_us == 20 && finer.sched_fifo_priority == 60);
  CHECK(options_of({"--cpu-dma-latency", "5"}).cpu_dma_latency_us == 5);
  bool refused = false;
  try {
    options_of({"--cpu-dma-latency", "-3"});
  } catch (const std::invalid_argument& error) {
    refused = std::string(error.what()).find("--cpu-dma-latency: -3") != std::string::npos;
  }
  CHECK(refused);
}

// The kernel's current CPU latency constraint: the smallest request any process holds.
bool read_cpu_latency_constraint(std::int32_t* value) {
  const int descriptor = open("/dev/cpu_dma_latency", O_RDONLY | O_CLOEXEC);
  if (descriptor < 0) return false;
  const bool complete = read(descriptor, value, sizeof(*value)) == static_cast<ssize_t>(sizeof(*value));
  close(descriptor);
  return complete;
}

void the_latency_request_is_in_force_while_held() {
  std::int32_t before = 0;
  const bool readable = read_cpu_latency_constraint(&before);
  RealtimeOptions options;
  options.cpu_dma_latency_us = 7;
  const RealtimeStatus status = prepare_process_for_realtime(options);
  if (!readable) {
    // Not root (the device is 0600): the request is refused and the refusal names the device.
    CHECK(status.cpu_dma_latency_us == -1);
    CHECK(status.problems.size() == 1 && status.problems[0].find("/dev/cpu_dma_latency") != std::string::npos);
    CHECK(status.summary().find("CPU latency request 7 us not applied") != std::string::npos);
    std::printf("/dev/cpu_dma_latency is not readable here: only the refusal was checked\n");
    return;
  }
  CHECK(status.cpu_dma_latency_us == 7 && status.problems.empty());
  CHECK(status.summary().find("CPU latency request 7 us") != std::string::npos);
  std::int32_t during = -1;
  CHECK(read_cpu_latency_constraint(&during));
  CHECK(during == (before < 7 ? before : 7));
}

}  // namespace

int main() {
  the_command_line_asks_for_the_options();
  the_latency_request_is_in_force_while_held();
  return pigeon_test::test_exit_code();
}
