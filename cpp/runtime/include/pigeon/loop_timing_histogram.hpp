// Preallocated histograms of a periodic loop's wake-up latency and compute time, with the loop's
// period, overrun and skipped-deadline counts. Recording never allocates.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace pigeon {

class LatencyHistogram {
 public:
  // bin_count bins of bin_width_ns each, plus one overflow bin. Throws std::invalid_argument
  // for a non-positive width or count.
  explicit LatencyHistogram(std::int64_t bin_width_ns = 1000, int bin_count = 10000);

  // Negative values count as 0.
  void record(std::int64_t value_ns) noexcept;
  void clear() noexcept;

  std::uint64_t count() const noexcept { return count_; }
  std::uint64_t overflow_count() const noexcept { return bins_.back(); }
  std::int64_t max_ns() const noexcept { return max_ns_; }
  std::int64_t bin_width_ns() const noexcept { return bin_width_ns_; }
  int bin_count() const noexcept { return static_cast<int>(bins_.size()) - 1; }
  std::uint64_t bin(int index) const noexcept { return bins_[static_cast<std::size_t>(index)]; }

  // The value below which at least `fraction` (0..1] of the recordings lie, resolved to the upper
  // edge of its bin and never above the largest recording; 0 when empty.
  std::int64_t percentile_ns(double fraction) const noexcept;

  // Sums the bins into out_bin_count bins of width_ns (a multiple of bin_width_ns); the last
  // output bin gets everything at or above (out_bin_count - 1) * width_ns. Saturates at INT32_MAX.
  void rebin(std::int64_t width_ns, std::int32_t* out, int out_bin_count) const noexcept;

 private:
  std::int64_t bin_width_ns_;
  std::vector<std::uint64_t> bins_;  // bin_count + overflow
  std::uint64_t count_ = 0;
  std::int64_t max_ns_ = 0;
};

struct LoopTiming {
  LoopTiming(std::string loop_name, std::int64_t period_ns);
  void clear() noexcept;

  std::string name;
  std::int64_t period_ns;
  LatencyHistogram wake_latency;  // deadline -> wake-up
  LatencyHistogram compute;       // the loop body
  std::uint64_t periods = 0;      // deadlines that came due (served or skipped)
  std::uint64_t overruns = 0;     // served deadlines whose work ended after the next deadline, plus skipped ones
  std::uint64_t skipped = 0;      // deadlines never served because the loop was more than a period late
};

}  // namespace pigeon
