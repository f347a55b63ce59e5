// A fixed set of worker threads for the lockstep simulator's per-vehicle loops: run(count, work)
// splits [0, count) into one contiguous part per thread (the caller's thread takes the first) and
// returns when every part is done. Which vehicle a thread gets never changes what is computed for
// it, so the result does not depend on the thread count. No allocation per run(); the workers
// spin briefly between runs, then sleep on a condition variable.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <thread>
#include <vector>

namespace pigeon {

class StepThreadPool {
 public:
  // threads >= 1 (1: no worker, run() calls work on the caller's thread).
  explicit StepThreadPool(int threads);
  ~StepThreadPool();
  StepThreadPool(const StepThreadPool&) = delete;
  StepThreadPool& operator=(const StepThreadPool&) = delete;

  int threads() const noexcept { return static_cast<int>(workers_.size()) + 1; }

  // Calls work(begin, end) once per thread over contiguous parts of [0, count); work must not throw.
  template <typename Work>
  void run(int count, Work& work) noexcept {
    auto part_work = [&work](int, int begin, int end) { work(begin, end); };
    run_parts(count, part_work);
  }
  // The same with work(part, begin, end), part in [0, threads()) (the caller's thread takes part 0).
  template <typename Work>
  void run_parts(int count, Work& work) noexcept {
    if (workers_.empty()) {
      work(0, 0, count);
      return;
    }
    dispatch(
        count, [](void* context, int part, int begin, int end) { (*static_cast<Work*>(context))(part, begin, end); },
        &work);
  }

 private:
  using PartFunction = void (*)(void* context, int part, int begin, int end);
  void dispatch(int count, PartFunction function, void* context) noexcept;
  void run_part(int part) noexcept;
  void worker_loop(int part) noexcept;

  std::vector<std::thread> workers_;
  PartFunction function_ = nullptr;
  void* context_ = nullptr;
  int count_ = 0;
  std::atomic<std::uint64_t> generation_{0};
  std::atomic<int> remaining_{0};
  std::atomic<bool> stopping_{false};
  std::mutex mutex_;
  std::condition_variable wake_;
};

}  // namespace pigeon
