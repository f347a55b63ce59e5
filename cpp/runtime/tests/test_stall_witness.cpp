// The stall witness's bookkeeping: which wake-ups count as the machine's stalls, the capacity
// limit, no allocation while recording, and the report.
#include <nlohmann/json.hpp>

#include <stdexcept>
#include <vector>

#include "allocation_counter.hpp"
#include "pigeon/stall_witness.hpp"
#include "test_support.hpp"

using namespace pigeon;

namespace {

constexpr std::int64_t kMillisecond = 1000000;

void stalls_at_or_above_the_threshold_are_kept() {
  StallRecord record(1, 10 * kMillisecond, 2);
  record.record(0, 50000);                                 // 50 us late: ordinary
  record.record(1 * kMillisecond, 11 * kMillisecond - 1);  // just under 10 ms
  record.record(20 * kMillisecond, 30 * kMillisecond);     // exactly 10 ms: a stall
  record.record(40 * kMillisecond, 190 * kMillisecond);    // 150 ms
  record.record(200 * kMillisecond, 230 * kMillisecond);   // a third stall: beyond the capacity
  CHECK(record.cpu() == 1);
  CHECK(record.wake_latency().count() == 5);
  CHECK(record.events().size() == 2 && record.events_not_kept() == 1);
  CHECK(record.events()[0].wake_ns == 30 * kMillisecond && record.events()[0].late_ns == 10 * kMillisecond);
  CHECK(record.events()[1].late_ns == 150 * kMillisecond);
  CHECK(record.largest_late_ns() == 150 * kMillisecond);
}

void recording_does_not_allocate() {
  StallRecord record(0, kMillisecond, 100);
  const long long before = pigeon_test::allocation_count();
  for (int k = 0; k < 1000; ++k) record.record(k * 2 * kMillisecond, k * 2 * kMillisecond + (k % 3) * kMillisecond);
  CHECK(pigeon_test::allocation_count() == before);
  CHECK(record.events().size() == 100 && record.events_not_kept() > 0);
}

void bad_settings_are_refused() {
  bool threshold_refused = false, capacity_refused = false;
  try {
    StallRecord(0, 0);
  } catch (const std::invalid_argument&) {
    threshold_refused = true;
  }
  try {
    StallRecord(0, kMillisecond, 0);
  } catch (const std::invalid_argument&) {
    capacity_refused = true;
  }
  CHECK(threshold_refused && capacity_refused);
}

void the_report_lists_every_cpu_and_its_stalls() {
  std::vector<StallRecord> records;
  records.emplace_back(0, 10 * kMillisecond);
  records.emplace_back(1, 10 * kMillisecond);
  records[0].record(0, 40000);
  records[1].record(5 * kMillisecond, 125 * kMillisecond);
  RealtimeStatus realtime;
  realtime.sched_priority = 99;
  realtime.problems.push_back("mlockall not applied: test");
  const nlohmann::json report = nlohmann::json::parse(
      stall_report_json(records, kMillisecond, "SCHED_DEADLINE 50 us every 1000 us", realtime, 1.0, 31.0));
  CHECK(report["period_us"] == 1000.0 && report["threshold_ms"] == 10.0 && report["sched_fifo_priority"] == 99);
  CHECK(report["scheduling"] == "SCHED_DEADLINE 50 us every 1000 us");
  CHECK(report["problems"].size() == 1 && report["monotonic_start_s"] == 1.0 && report["monotonic_end_s"] == 31.0);
  CHECK(report["cpus"].size() == 2 && report["cpus"][0]["stalls"].empty());
  CHECK(report["cpus"][1]["stalls"].size() == 1);
  CHECK_NEAR(report["cpus"][1]["stalls"][0]["late_ms"].get<double>(), 120.0, 1e-9);
  CHECK_NEAR(report["cpus"][1]["stalls"][0]["monotonic_s"].get<double>(), 0.125, 1e-12);
  CHECK(report["stall_count"] == 1);
  CHECK_NEAR(report["largest_late_ms"].get<double>(), 120.0, 1e-9);
}

}  // namespace

int main() {
  stalls_at_or_above_the_threshold_are_kept();
  recording_does_not_allocate();
  bad_settings_are_refused();
  the_report_lists_every_cpu_and_its_stalls();
  return pigeon_test::test_exit_code();
}
