// One CPU's record of the machine's stalls, and the witness's JSON report.
#include "pigeon/stall_witness.hpp"

#include <nlohmann/json.hpp>
#include <stdexcept>

namespace pigeon {

StallRecord::StallRecord(int cpu, std::int64_t threshold_ns, int capacity) : cpu_(cpu), threshold_ns_(threshold_ns) {
  if (threshold_ns <= 0) {
    throw std::invalid_argument("threshold: " + std::to_string(threshold_ns) + " ns: expected a positive time");
  }
  if (capacity <= 0) throw std::invalid_argument("capacity: " + std::to_string(capacity) + ": expected at least 1");
  events_.reserve(static_cast<std::size_t>(capacity));
}

void StallRecord::record(std::int64_t deadline_ns, std::int64_t wake_ns) noexcept {
  const std::int64_t late = wake_ns - deadline_ns;
  wake_latency_.record(late);
  if (late < threshold_ns_) return;
  if (events_.size() < events_.capacity()) {
    events_.push_back(StallEvent{wake_ns, late});  // within the reserved capacity: no allocation
  } else {
    ++events_not_kept_;
  }
}

std::string stall_report_json(const std::vector<StallRecord>& records, std::int64_t period_ns,
                              const std::string& scheduling, const RealtimeStatus& realtime, double monotonic_start_s,
                              double monotonic_end_s) {
  nlohmann::json report;
  report["scheduling"] = scheduling;
  report["period_us"] = static_cast<double>(period_ns) / 1e3;
  report["threshold_ms"] = records.empty() ? 0.0 : static_cast<double>(records.front().threshold_ns()) / 1e6;
  report["sched_fifo_priority"] = realtime.sched_priority;
  report["memory_locked"] = realtime.memory_locked;
  report["problems"] = realtime.problems;
  report["monotonic_start_s"] = monotonic_start_s;
  report["monotonic_end_s"] = monotonic_end_s;
  double largest_ms = 0.0;
  std::uint64_t stall_count = 0;
  nlohmann::json cpus = nlohmann::json::array();
  for (const StallRecord& record : records) {
    nlohmann::json stalls = nlohmann::json::array();
    for (const StallEvent& event : record.events()) {
      stalls.push_back({{"monotonic_s", static_cast<double>(event.wake_ns) * 1e-9},
                        {"late_ms", static_cast<double>(event.late_ns) * 1e-6}});
    }
    const LatencyHistogram& latency = record.wake_latency();
    cpus.push_back({{"cpu", record.cpu()},
                    {"wakeups", latency.count()},
                    {"wakeup_latency_us",
                     {{"p50", static_cast<double>(latency.percentile_ns(0.5)) / 1e3},
                      {"p99", static_cast<double>(latency.percentile_ns(0.99)) / 1e3},
                      {"max", static_cast<double>(latency.max_ns()) / 1e3}}},
                    {"stalls", stalls},
                    {"stalls_not_kept", record.events_not_kept()}});
    stall_count += record.events().size() + record.events_not_kept();
    const double late_ms = static_cast<double>(record.largest_late_ns()) * 1e-6;
    if (late_ms > largest_ms) largest_ms = late_ms;
  }
  report["cpus"] = cpus;
  report["stall_count"] = stall_count;
  report["largest_late_ms"] = largest_ms;
  return report.dump(1) + "\n";
}

}  // namespace pigeon
