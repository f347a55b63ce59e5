// StepThreadPool: a generation counter publishes each run, a countdown says when the parts are done.
#include "pigeon/step_thread_pool.hpp"

#include <stdexcept>
#include <string>

namespace pigeon {
namespace {

// About 20-50 us of polling before a worker sleeps: longer than the gap between two runs of one
// physics step, much shorter than a scheduler slice on a busy machine.
constexpr int kSpinsBeforeSleeping = 4000;

inline void pause_briefly() noexcept {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#else
  std::this_thread::yield();
#endif
}

}  // namespace

StepThreadPool::StepThreadPool(int threads) {
  if (threads < 1) throw std::invalid_argument("threads: " + std::to_string(threads) + ": expected at least 1");
  workers_.reserve(static_cast<std::size_t>(threads - 1));
  for (int part = 1; part < threads; ++part) workers_.emplace_back([this, part] { worker_loop(part); });
}

StepThreadPool::~StepThreadPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_.store(true, std::memory_order_release);
    generation_.fetch_add(1, std::memory_order_release);
  }
  wake_.notify_all();
  for (std::thread& worker : workers_) worker.join();
}

void StepThreadPool::run_part(int part) noexcept {
  const long long threads = static_cast<long long>(workers_.size()) + 1;
  const int begin = static_cast<int>(count_ * part / threads);
  const int end = static_cast<int>(count_ * (part + 1) / threads);
  if (begin < end) function_(context_, part, begin, end);
}

void StepThreadPool::dispatch(int count, PartFunction function, void* context) noexcept {
  function_ = function;
  context_ = context;
  count_ = count;
  remaining_.store(static_cast<int>(workers_.size()), std::memory_order_relaxed);
  {
    // Under the lock, so that a worker between its last poll and its sleep cannot miss the run.
    std::lock_guard<std::mutex> lock(mutex_);
    generation_.fetch_add(1, std::memory_order_release);
  }
  wake_.notify_all();
  run_part(0);
  for (int spins = 0; remaining_.load(std::memory_order_acquire) != 0; ++spins) {
    if (spins < kSpinsBeforeSleeping) {
      pause_briefly();
    } else {
      std::this_thread::yield();
    }
  }
}

void StepThreadPool::worker_loop(int part) noexcept {
  std::uint64_t seen = 0;
  for (;;) {
    for (int spins = 0; generation_.load(std::memory_order_acquire) == seen; ++spins) {
      if (spins < kSpinsBeforeSleeping) {
        pause_briefly();
        continue;
      }
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [this, seen] { return generation_.load(std::memory_order_acquire) != seen; });
    }
    seen = generation_.load(std::memory_order_acquire);
    if (stopping_.load(std::memory_order_acquire)) return;
    run_part(part);
    remaining_.fetch_sub(1, std::memory_order_acq_rel);
  }
}

}  // namespace pigeon
