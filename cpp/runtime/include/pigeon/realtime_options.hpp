// Optional real-time settings of a runtime process: SCHED_FIFO for the loop thread, mlockall,
// CPU pinning, a CPU wake-up latency request. Off by default; used when the system permits them and reported when it
// does not (the process then runs on as an ordinary one).
#pragma once

#include <string>
#include <vector>

namespace pigeon {

struct RealtimeOptions {
  int sched_fifo_priority = 0;  // 1..99 for SCHED_FIFO, 0: leave the scheduler alone
  bool lock_memory = false;     // mlockall(MCL_CURRENT | MCL_FUTURE)
  int cpu = -1;                 // pin the loop thread to this CPU, -1: do not pin
  // Holds a PM QoS request on /dev/cpu_dma_latency for as long as the process runs, -1: none. At
  // 0 idle CPUs poll instead of halting, which on a virtual machine spares each wake-up the trip
  // through the hypervisor (measured on the project's 2-core VM: 250 Hz wake-up p99 1-3 ms -> 0.1 ms).
  int cpu_dma_latency_us = -1;
};

// What --realtime asks for when no finer option is given.
constexpr int kDefaultRealtimePriority = 80;

struct RealtimeStatus {
  int sched_priority = 0;          // of the loop thread; 0 unless SCHED_FIFO is in force
  int receive_sched_priority = 0;  // of the threads created after prepare_process_for_realtime
  bool memory_locked = false;
  int cpu = -1;
  int cpu_dma_latency_us = -1;        // the request held, -1: none
  std::vector<std::string> problems;  // one line per option that could not be applied, with why
  std::string summary() const;        // one line for the log
};

// Step 1, first thing in main, before any other thread exists: mlockall, the CPU latency request, and with SCHED_FIFO
// the calling thread moves to priority - 1, so that every thread it creates from now on (the LCM receive thread and
// LCM's own udpm thread, which inherit it) can feed the loop without being starved by real-time loops. Never throws.
RealtimeStatus prepare_process_for_realtime(const RealtimeOptions& options);
// Step 2, in the loop thread once the other threads exist: SCHED_FIFO at the priority and the CPU
// pin (the pin is not inherited by threads created before it). Never throws.
void apply_loop_thread_options(const RealtimeOptions& options, RealtimeStatus* status);

}  // namespace pigeon
