// Periodic loops on CLOCK_MONOTONIC with absolute deadlines (clock_nanosleep TIMER_ABSTIME).
// PeriodicLoop is the bookkeeping of one loop's deadlines and timing, driven by times given as
// arguments (testable without a clock); run_periodic_loops() adds the clock and runs several
// loops of different rates in one thread, each against its own deadlines.
#pragma once

#include <atomic>
#include <cstdint>
#include <string>

#include "pigeon/loop_timing_histogram.hpp"

namespace pigeon {

std::int64_t monotonic_now_ns() noexcept;
// Microseconds since the Unix epoch (CLOCK_REALTIME): the utime of LCM messages and log events.
std::int64_t realtime_now_utime() noexcept;
// Sleeps until the absolute CLOCK_MONOTONIC time; returns early (false) when a signal interrupts.
bool sleep_until_monotonic_ns(std::int64_t deadline_ns) noexcept;

enum class MissedDeadlinePolicy {
  // A controller: when more than a period late, the deadlines already passed are skipped (counted)
  // and the loop runs once, late, for the latest of them.
  Skip,
  // A simulation: every deadline is served, back to back when late, so simulated time keeps up with
  // the clock; more than max_catch_up_periods behind, the rest are skipped as above.
  CatchUp,
};

class PeriodicLoop {
 public:
  // Throws std::invalid_argument for a non-positive rate or max_catch_up_periods < 1.
  PeriodicLoop(std::string name, double rate_hz, MissedDeadlinePolicy policy = MissedDeadlinePolicy::Skip,
               int max_catch_up_periods = 100);

  void start(std::int64_t first_deadline_ns) noexcept { deadline_ns_ = first_deadline_ns; }
  std::int64_t deadline_ns() const noexcept { return deadline_ns_; }
  bool is_due(std::int64_t now_ns) const noexcept { return now_ns >= deadline_ns_; }
  std::int64_t period_ns() const noexcept { return timing_.period_ns; }

  // The body for the current deadline ran: the thread woke at wake_ns, the body took compute_ns,
  // and everything (publishing included) was done at end_ns. Records and moves to the next deadline.
  void complete(std::int64_t wake_ns, std::int64_t compute_ns, std::int64_t end_ns) noexcept;

  const LoopTiming& timing() const noexcept { return timing_; }
  LoopTiming& timing() noexcept { return timing_; }

 private:
  LoopTiming timing_;
  MissedDeadlinePolicy policy_;
  int max_catch_up_periods_;
  std::int64_t deadline_ns_ = 0;
};

// Runs loops[0 .. loop_count-1] in the calling thread until stop is set or step returns false:
// sleeps to the earliest deadline, then calls on_wake(wake_ns) (work every wake-up shares, such as
// taking in what the sockets received; not counted as any loop's compute time, but in its
// overruns) and serves every due loop in array order (so list the loops in the order their work
// must happen when deadlines coincide). step(index, wake_ns) runs the body and returns false to
// stop; publish(index) sends what it produced (not counted as compute time either). on_wake
// returns false to stop. All loops start at first_deadline_ns.
template <typename Wake, typename Step, typename Publish>
void run_periodic_loops(PeriodicLoop* loops, int loop_count, std::int64_t first_deadline_ns,
                        const std::atomic<bool>& stop, Wake&& on_wake, Step&& step, Publish&& publish) {
  for (int index = 0; index < loop_count; ++index) loops[index].start(first_deadline_ns);
  while (!stop.load(std::memory_order_relaxed)) {
    std::int64_t earliest = loops[0].deadline_ns();
    for (int index = 1; index < loop_count; ++index) {
      if (loops[index].deadline_ns() < earliest) earliest = loops[index].deadline_ns();
    }
    if (!sleep_until_monotonic_ns(earliest)) continue;  // a signal: look at stop again
    const std::int64_t wake_ns = monotonic_now_ns();
    if (!on_wake(wake_ns)) return;
    for (int index = 0; index < loop_count; ++index) {
      if (!loops[index].is_due(wake_ns)) continue;
      const std::int64_t body_start = monotonic_now_ns();
      const bool keep_going = step(index, wake_ns);
      const std::int64_t body_end = monotonic_now_ns();
      publish(index);
      loops[index].complete(wake_ns, body_end - body_start, monotonic_now_ns());
      if (!keep_going) return;
    }
  }
}

// The same without work on every wake-up.
template <typename Step, typename Publish>
void run_periodic_loops(PeriodicLoop* loops, int loop_count, std::int64_t first_deadline_ns,
                        const std::atomic<bool>& stop, Step&& step, Publish&& publish) {
  run_periodic_loops(
      loops, loop_count, first_deadline_ns, stop, [](std::int64_t) { return true; }, step, publish);
}

}  // namespace pigeon
