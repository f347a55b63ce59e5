// Preallocated latency histograms of the runtime's periodic loops.
#include "pigeon/loop_timing_histogram.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

namespace pigeon {

LatencyHistogram::LatencyHistogram(std::int64_t bin_width_ns, int bin_count) : bin_width_ns_(bin_width_ns) {
  if (bin_width_ns <= 0) {
    throw std::invalid_argument("bin_width_ns: " + std::to_string(bin_width_ns) + ": expected a positive width");
  }
  if (bin_count <= 0) {
    throw std::invalid_argument("bin_count: " + std::to_string(bin_count) + ": expected at least one bin");
  }
  bins_.assign(static_cast<std::size_t>(bin_count) + 1, 0);
}

void LatencyHistogram::record(std::int64_t value_ns) noexcept {
  if (value_ns < 0) value_ns = 0;
  const std::int64_t index = value_ns / bin_width_ns_;
  const std::size_t last = bins_.size() - 1;
  ++bins_[index >= static_cast<std::int64_t>(last) ? last : static_cast<std::size_t>(index)];
  ++count_;
  if (value_ns > max_ns_) max_ns_ = value_ns;
}

void LatencyHistogram::clear() noexcept {
  std::fill(bins_.begin(), bins_.end(), 0);
  count_ = 0;
  max_ns_ = 0;
}

std::int64_t LatencyHistogram::percentile_ns(double fraction) const noexcept {
  if (count_ == 0 || !(fraction > 0.0)) return 0;
  if (fraction > 1.0) fraction = 1.0;
  const std::uint64_t rank =
      std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::ceil(fraction * static_cast<double>(count_) - 1e-9)));
  std::uint64_t cumulative = 0;
  const std::size_t last = bins_.size() - 1;
  for (std::size_t index = 0; index < last; ++index) {
    cumulative += bins_[index];
    if (cumulative >= rank)
      return std::min<std::int64_t>(static_cast<std::int64_t>(index + 1) * bin_width_ns_, max_ns_);
  }
  return max_ns_;  // in the overflow bin: the largest recording is the best bound known
}

void LatencyHistogram::rebin(std::int64_t width_ns, std::int32_t* out, int out_bin_count) const noexcept {
  if (out_bin_count <= 0) return;
  std::fill(out, out + out_bin_count, 0);
  const std::int64_t factor = std::max<std::int64_t>(1, width_ns / bin_width_ns_);
  constexpr std::uint64_t kCountMax = static_cast<std::uint64_t>(std::numeric_limits<std::int32_t>::max());
  auto add = [&](int target, std::uint64_t amount) {
    const std::uint64_t sum = static_cast<std::uint64_t>(out[target]) + amount;
    out[target] = static_cast<std::int32_t>(std::min(sum, kCountMax));
  };
  const std::size_t last = bins_.size() - 1;
  for (std::size_t index = 0; index < last; ++index) {
    if (bins_[index] == 0) continue;
    const std::int64_t target = static_cast<std::int64_t>(index) / factor;
    add(target >= out_bin_count - 1 ? out_bin_count - 1 : static_cast<int>(target), bins_[index]);
  }
  add(out_bin_count - 1, bins_[last]);
}

LoopTiming::LoopTiming(std::string loop_name, std::int64_t period) : name(std::move(loop_name)), period_ns(period) {}

void LoopTiming::clear() noexcept {
  wake_latency.clear();
  compute.clear();
  periods = 0;
  overruns = 0;
  skipped = 0;
}

}  // namespace pigeon
