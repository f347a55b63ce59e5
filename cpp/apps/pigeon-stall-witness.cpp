// pigeon-stall-witness: one watching thread per online CPU, waking every period on absolute
// CLOCK_MONOTONIC deadlines and recording every wake-up later than the threshold
// (stall_witness.hpp). With --sched-deadline the threads are SCHED_DEADLINE, above every
// SCHED_FIFO thread and exempt from the kernel's real-time throttling (which holds all SCHED_FIFO
// threads off for the rest of a second once they have used 95 % of it: the runtime's own
// overload, not the machine's); such a thread late by tens of milliseconds means the machine
// stopped (on a virtual machine, its host). Deadline threads cannot be pinned; otherwise each is
// pinned to its CPU at --sched-fifo PRIO. Runs until SIGTERM, SIGINT or --duration, then writes
// the JSON report to --output.
#include <pthread.h>
#include <sched.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "pigeon/periodic_loop.hpp"
#include "pigeon/realtime_options.hpp"
#include "pigeon/runtime_process.hpp"
#include "pigeon/stall_witness.hpp"

namespace {

const char* kUsage =
    "usage: pigeon-stall-witness --output FILE.json [--period-us US] [--threshold-ms MS] [--duration S]\n"
    "                            [--sched-deadline] [--sched-fifo PRIO] [--mlockall]\n";

// The kernel's struct sched_attr (glibc has no wrapper for sched_setattr).
struct DeadlineAttributes {
  std::uint32_t size;
  std::uint32_t sched_policy;
  std::uint64_t sched_flags;
  std::int32_t sched_nice;
  std::uint32_t sched_priority;
  std::uint64_t sched_runtime, sched_deadline, sched_period;
};

constexpr std::uint64_t kDeadlineRuntimeNs = 50000;  // per period: far more than a wake-up takes

int become_deadline_thread(std::int64_t period_ns) {
  DeadlineAttributes attributes{};
  attributes.size = sizeof(attributes);
  attributes.sched_policy = SCHED_DEADLINE;
  attributes.sched_runtime = kDeadlineRuntimeNs;
  attributes.sched_deadline = attributes.sched_period = static_cast<std::uint64_t>(period_ns);
  return syscall(SYS_sched_setattr, 0, &attributes, 0) == 0 ? 0 : errno;
}

// Deadline, or pinned and at the priority, before the first deadline; refusals are counted.
void watch_cpu(pigeon::StallRecord* record, std::int64_t period_ns, std::int64_t end_ns, bool deadline_policy,
               int priority, const std::atomic<bool>& stop, std::atomic<int>* refusals) {
  if (deadline_policy) {
    if (become_deadline_thread(period_ns) != 0) refusals->fetch_add(1);
  } else {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(record->cpu(), &set);
    if (pthread_setaffinity_np(pthread_self(), sizeof(set), &set) != 0) refusals->fetch_add(1);
    if (priority > 0) {
      sched_param parameters{};
      parameters.sched_priority = priority;
      pthread_setschedparam(pthread_self(), SCHED_FIFO, &parameters);
    }
  }
  std::int64_t deadline = pigeon::monotonic_now_ns() + period_ns;
  while (!stop.load(std::memory_order_relaxed) && deadline < end_ns) {
    if (!pigeon::sleep_until_monotonic_ns(deadline)) continue;
    const std::int64_t wake = pigeon::monotonic_now_ns();
    record->record(deadline, wake);
    deadline += period_ns;
    if (wake >= deadline) deadline += ((wake - deadline) / period_ns + 1) * period_ns;  // one record per stall
  }
}

}  // namespace

int main(int argc, char** argv) {
  using namespace pigeon;
  std::string output;
  int period_us = 1000, threshold_ms = 10, duration_s = 0;
  RealtimeOptions options;
  bool deadline_policy = false;
  try {
    const CommandLine command_line(argc, argv, {"output", "period-us", "threshold-ms", "duration", "sched-fifo"},
                                   {"sched-deadline", "mlockall", "help"});
    if (command_line.has("help")) {
      std::fputs(kUsage, stdout);
      return 0;
    }
    output = command_line.require("output");
    period_us = command_line.integer("period-us", period_us, 100, 1000000);
    threshold_ms = command_line.integer("threshold-ms", threshold_ms, 1, 10000);
    duration_s = command_line.integer("duration", duration_s, 0, 86400 * 7);
    options.sched_fifo_priority = command_line.integer("sched-fifo", 0, 1, 99);
    options.lock_memory = command_line.has("mlockall");
    deadline_policy = command_line.has("sched-deadline");
  } catch (const std::exception& error) {
    std::fprintf(stderr, "pigeon-stall-witness: %s\n%s", error.what(), kUsage);
    return 2;
  }
  const std::string::size_type slash = output.rfind('/');
  const std::string directory = slash == std::string::npos ? "." : output.substr(0, slash + 1);
  if (access(directory.c_str(), W_OK) != 0) {
    std::fprintf(stderr, "pigeon-stall-witness: --output %s: the directory %s cannot be written\n", output.c_str(),
                 directory.c_str());
    return 2;
  }

  std::atomic<bool> stop{false};
  install_stop_signal_handlers(&stop);
  RealtimeOptions process_options = options;
  process_options.sched_fifo_priority = 0;  // the watching threads take the priority themselves
  RealtimeStatus realtime = prepare_process_for_realtime(process_options);
  if (options.sched_fifo_priority > 0) {
    // Tried here once so that a refusal is reported; each thread then sets it for itself.
    RealtimeStatus probe;
    apply_loop_thread_options(options, &probe);
    realtime.sched_priority = probe.sched_priority;
    realtime.problems.insert(realtime.problems.end(), probe.problems.begin(), probe.problems.end());
  }
  const int cpu_count = static_cast<int>(sysconf(_SC_NPROCESSORS_ONLN));
  const std::int64_t period_ns = static_cast<std::int64_t>(period_us) * 1000;
  if (deadline_policy) {
    // Tried once here, in a thread of its own, so that a refusal falls back to SCHED_FIFO for all.
    int error = 0;
    std::thread([&] { error = become_deadline_thread(period_ns); }).join();
    if (error != 0) {
      realtime.problems.push_back(std::string("SCHED_DEADLINE not applied (") + std::strerror(error) +
                                  "): SCHED_FIFO instead, which the kernel's real-time throttling also holds off");
      deadline_policy = false;
    }
  }
  std::string scheduling = "SCHED_OTHER, pinned";
  if (deadline_policy) {
    scheduling = "SCHED_DEADLINE " + std::to_string(kDeadlineRuntimeNs / 1000) + " us every " +
                 std::to_string(period_us) + " us, not pinned";
  } else if (realtime.sched_priority > 0) {
    scheduling = "SCHED_FIFO " + std::to_string(realtime.sched_priority) + ", pinned";
  }
  const std::int64_t start_ns = monotonic_now_ns();
  const std::int64_t end_ns =
      duration_s > 0 ? start_ns + static_cast<std::int64_t>(duration_s) * 1000000000LL : INT64_MAX;
  std::vector<StallRecord> records;
  records.reserve(static_cast<std::size_t>(cpu_count));
  for (int cpu = 0; cpu < cpu_count; ++cpu)
    records.emplace_back(cpu, static_cast<std::int64_t>(threshold_ms) * 1000000);
  std::atomic<int> refusals{0};
  std::vector<std::thread> threads;
  for (StallRecord& record : records) {
    threads.emplace_back(watch_cpu, &record, period_ns, end_ns, deadline_policy, realtime.sched_priority,
                         std::cref(stop), &refusals);
  }
  std::fprintf(stderr, "pigeon-stall-witness: %d watching threads (%s), every %d us, stalls from %d ms; %s\n",
               cpu_count, scheduling.c_str(), period_us, threshold_ms, realtime.summary().c_str());
  for (std::thread& thread : threads) thread.join();
  if (refusals.load() > 0) {
    realtime.problems.push_back(std::to_string(refusals.load()) + " watching threads could not be " +
                                (deadline_policy ? "made SCHED_DEADLINE" : "pinned"));
  }
  const std::string report =
      stall_report_json(records, period_ns, scheduling, realtime, static_cast<double>(start_ns) * 1e-9,
                        static_cast<double>(monotonic_now_ns()) * 1e-9);
  const std::string partial = output + ".partial";
  {
    std::ofstream stream(partial);
    stream << report;
    if (!stream) {
      std::fprintf(stderr, "pigeon-stall-witness: %s: cannot be written\n", partial.c_str());
      return 1;
    }
  }
  if (std::rename(partial.c_str(), output.c_str()) != 0) {
    std::fprintf(stderr, "pigeon-stall-witness: %s: cannot be renamed to %s\n", partial.c_str(), output.c_str());
    return 1;
  }
  for (const StallRecord& record : records) {
    std::fprintf(stderr, "pigeon-stall-witness: CPU %d: %llu stalls, largest %.1f ms\n", record.cpu(),
                 static_cast<unsigned long long>(record.events().size() + record.events_not_kept()),
                 static_cast<double>(record.largest_late_ns()) * 1e-6);
  }
  return 0;
}
