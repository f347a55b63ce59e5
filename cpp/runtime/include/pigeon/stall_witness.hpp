// How long the machine itself keeps a real-time thread from running. A virtual machine's host can
// pause its CPUs for tens of milliseconds, and nothing the runtime does can meet a deadline then;
// the witness (pigeon-stall-witness, one SCHED_DEADLINE thread per CPU, waking on absolute
// deadlines) records those stalls so that a run's missed deadlines can be told apart from the
// machine's. StallRecord is one watching thread's bookkeeping, driven by times given as arguments.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "pigeon/loop_timing_histogram.hpp"
#include "pigeon/realtime_options.hpp"

namespace pigeon {

struct StallEvent {
  std::int64_t wake_ns = 0;  // CLOCK_MONOTONIC when the thread finally ran
  std::int64_t late_ns = 0;  // how long after its deadline
};

class StallRecord {
 public:
  // Wake-ups at least threshold_ns late are kept as events, up to capacity (the rest are counted).
  // Throws std::invalid_argument for a non-positive threshold or capacity.
  StallRecord(int cpu, std::int64_t threshold_ns, int capacity = 4096);

  void record(std::int64_t deadline_ns, std::int64_t wake_ns) noexcept;  // no allocation

  int cpu() const noexcept { return cpu_; }
  std::int64_t threshold_ns() const noexcept { return threshold_ns_; }
  const LatencyHistogram& wake_latency() const noexcept { return wake_latency_; }
  const std::vector<StallEvent>& events() const noexcept { return events_; }
  std::uint64_t events_not_kept() const noexcept { return events_not_kept_; }
  std::int64_t largest_late_ns() const noexcept { return wake_latency_.max_ns(); }

 private:
  int cpu_;
  std::int64_t threshold_ns_;
  LatencyHistogram wake_latency_;
  std::vector<StallEvent> events_;  // reserved to the capacity once: never grows
  std::uint64_t events_not_kept_ = 0;
};

// The witness's report: its settings, how its threads were scheduled, what did not take effect,
// and per CPU the wake-up latency p50/p99/max and the stalls (times in s of CLOCK_MONOTONIC,
// lateness in ms).
std::string stall_report_json(const std::vector<StallRecord>& records, std::int64_t period_ns,
                              const std::string& scheduling, const RealtimeStatus& realtime, double monotonic_start_s,
                              double monotonic_end_s);

}  // namespace pigeon
