// CLOCK_MONOTONIC deadlines for the runtime's periodic loops, and their bookkeeping.
#include "pigeon/periodic_loop.hpp"

#include <cerrno>
#include <cmath>
#include <ctime>
#include <stdexcept>
#include <utility>

namespace pigeon {

std::int64_t monotonic_now_ns() noexcept {
  timespec now{};
  clock_gettime(CLOCK_MONOTONIC, &now);
  return static_cast<std::int64_t>(now.tv_sec) * 1000000000LL + now.tv_nsec;
}

std::int64_t realtime_now_utime() noexcept {
  timespec now{};
  clock_gettime(CLOCK_REALTIME, &now);
  return static_cast<std::int64_t>(now.tv_sec) * 1000000LL + now.tv_nsec / 1000;
}

bool sleep_until_monotonic_ns(std::int64_t deadline_ns) noexcept {
  timespec deadline{};
  deadline.tv_sec = static_cast<time_t>(deadline_ns / 1000000000LL);
  deadline.tv_nsec = static_cast<long>(deadline_ns % 1000000000LL);
  return clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &deadline, nullptr) != EINTR;
}

namespace {

std::int64_t period_from_rate(double rate_hz) {
  if (!(std::isfinite(rate_hz) && rate_hz > 0.0)) {
    throw std::invalid_argument("rate_hz: " + std::to_string(rate_hz) + ": expected a positive rate");
  }
  return static_cast<std::int64_t>(std::llround(1e9 / rate_hz));
}

}  // namespace

PeriodicLoop::PeriodicLoop(std::string name, double rate_hz, MissedDeadlinePolicy policy, int max_catch_up_periods)
    : timing_(std::move(name), period_from_rate(rate_hz)),
      policy_(policy),
      max_catch_up_periods_(max_catch_up_periods) {
  if (max_catch_up_periods < 1) {
    throw std::invalid_argument("max_catch_up_periods: " + std::to_string(max_catch_up_periods) +
                                ": expected at least 1");
  }
}

void PeriodicLoop::complete(std::int64_t wake_ns, std::int64_t compute_ns, std::int64_t end_ns) noexcept {
  const std::int64_t period = timing_.period_ns;
  ++timing_.periods;
  timing_.wake_latency.record(wake_ns - deadline_ns_);
  timing_.compute.record(compute_ns);
  deadline_ns_ += period;
  if (end_ns > deadline_ns_) ++timing_.overruns;
  // Deadlines that passed entirely are skipped; a catching-up loop first serves up to
  // max_catch_up_periods of them.
  const std::int64_t allowed_backlog = policy_ == MissedDeadlinePolicy::CatchUp ? max_catch_up_periods_ : 0;
  const std::int64_t behind = end_ns - deadline_ns_;
  if (behind >= period) {
    const std::int64_t passed = behind / period;  // deadlines after the next one that are already over
    if (passed > allowed_backlog) {
      const std::int64_t skip = passed - allowed_backlog;
      deadline_ns_ += skip * period;
      timing_.skipped += static_cast<std::uint64_t>(skip);
      timing_.periods += static_cast<std::uint64_t>(skip);
      timing_.overruns += static_cast<std::uint64_t>(skip);
    }
  }
}

}  // namespace pigeon
