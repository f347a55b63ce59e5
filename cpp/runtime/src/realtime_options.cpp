// SCHED_FIFO, mlockall, CPU pinning and the CPU latency request for the runtime's loop threads, when permitted.
#include "pigeon/realtime_options.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <unistd.h>

#include <fcntl.h>

#include <cerrno>
#include <cstdint>
#include <cstring>

namespace pigeon {
namespace {

// Touches this much stack so that its pages are resident before the loops start.
void prefault_stack() {
  constexpr std::size_t kStackPrefault = 256 * 1024;
  volatile unsigned char buffer[kStackPrefault];
  for (std::size_t k = 0; k < kStackPrefault; k += 4096) buffer[k] = 0;
  asm volatile("" : : "r"(buffer) : "memory");  // keeps the writes
}

std::string error_text(int error) { return std::string(std::strerror(error)); }

bool set_fifo_priority(int priority, const char* what, RealtimeStatus* status) {
  const int lowest = sched_get_priority_min(SCHED_FIFO);
  const int highest = sched_get_priority_max(SCHED_FIFO);
  if (priority < lowest || priority > highest) {
    status->problems.push_back(std::string("SCHED_FIFO ") + std::to_string(priority) + " for the " + what +
                               " not applied: expected a priority in [" + std::to_string(lowest) + ", " +
                               std::to_string(highest) + "]");
    return false;
  }
  sched_param parameters{};
  parameters.sched_priority = priority;
  const int error = pthread_setschedparam(pthread_self(), SCHED_FIFO, &parameters);
  if (error != 0) {
    status->problems.push_back(std::string("SCHED_FIFO ") + std::to_string(priority) + " for the " + what +
                               " not applied: " + error_text(error));
    return false;
  }
  return true;
}

// The kernel keeps the request while this descriptor is open: to the end of the process.
bool hold_cpu_dma_latency(int latency_us, RealtimeStatus* status) {
  static int held_descriptor = -1;
  if (held_descriptor < 0) held_descriptor = open("/dev/cpu_dma_latency", O_WRONLY | O_CLOEXEC);
  if (held_descriptor < 0) {
    status->problems.push_back("CPU latency request " + std::to_string(latency_us) +
                               " us not applied: /dev/cpu_dma_latency: " + error_text(errno));
    return false;
  }
  const std::int32_t request = latency_us;
  if (write(held_descriptor, &request, sizeof(request)) != static_cast<ssize_t>(sizeof(request))) {
    status->problems.push_back("CPU latency request " + std::to_string(latency_us) +
                               " us not applied: " + error_text(errno));
    return false;
  }
  return true;
}

}  // namespace

std::string RealtimeStatus::summary() const {
  std::string text = "realtime: ";
  text += sched_priority > 0 ? "loop SCHED_FIFO " + std::to_string(sched_priority) : std::string("loop SCHED_OTHER");
  if (receive_sched_priority > 0) text += ", other threads SCHED_FIFO " + std::to_string(receive_sched_priority);
  text += memory_locked ? ", memory locked" : ", memory not locked";
  text += cpu >= 0 ? ", loop pinned to CPU " + std::to_string(cpu) : std::string(", not pinned");
  if (cpu_dma_latency_us >= 0) text += ", CPU latency request " + std::to_string(cpu_dma_latency_us) + " us";
  for (const std::string& problem : problems) text += "; " + problem;
  return text;
}

RealtimeStatus prepare_process_for_realtime(const RealtimeOptions& options) {
  RealtimeStatus status;
  if (options.lock_memory) {
    if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
      status.memory_locked = true;
      prefault_stack();
    } else {
      status.problems.push_back("mlockall not applied: " + error_text(errno));
    }
  }
  if (options.cpu_dma_latency_us >= 0 && hold_cpu_dma_latency(options.cpu_dma_latency_us, &status)) {
    status.cpu_dma_latency_us = options.cpu_dma_latency_us;
  }
  if (options.sched_fifo_priority > 1 && set_fifo_priority(options.sched_fifo_priority - 1, "other threads", &status)) {
    status.receive_sched_priority = options.sched_fifo_priority - 1;
  }
  return status;
}

void apply_loop_thread_options(const RealtimeOptions& options, RealtimeStatus* status) {
  if (options.cpu >= 0) {
    const long cpus = sysconf(_SC_NPROCESSORS_ONLN);
    if (options.cpu >= cpus || options.cpu >= CPU_SETSIZE) {
      status->problems.push_back("CPU " + std::to_string(options.cpu) + " not pinned: this machine has " +
                                 std::to_string(cpus) + " CPUs online");
    } else {
      cpu_set_t set;
      CPU_ZERO(&set);
      CPU_SET(options.cpu, &set);
      const int error = pthread_setaffinity_np(pthread_self(), sizeof(set), &set);
      if (error == 0) {
        status->cpu = options.cpu;
      } else {
        status->problems.push_back("CPU " + std::to_string(options.cpu) + " not pinned: " + error_text(error));
      }
    }
  }
  if (options.sched_fifo_priority > 0 && set_fifo_priority(options.sched_fifo_priority, "loop thread", status)) {
    status->sched_priority = options.sched_fifo_priority;
  }
}

}  // namespace pigeon
