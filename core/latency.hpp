#pragma once
// Latency statistics in fixed memory: a histogram of 1 us bins, filled per sample
// without allocation, read as percentiles.

#include <cstdint>
#include <vector>

namespace twr::core {

class LatencyHistogram {
 public:
  /// Bins of 1 us from 0 to max_us; larger samples land in an overflow bin (reported
  /// as max_us when a percentile falls there).
  explicit LatencyHistogram(std::uint32_t max_us = 100'000);

  /// Adds one sample [us]; negative values count as 0. Never allocates.
  void add(double us) noexcept;
  void clear() noexcept;

  std::uint64_t count() const noexcept { return count_; }
  /// The smallest bin edge below which a fraction q of the samples lie [us] (q in [0, 1]);
  /// 0 when empty.
  double percentile(double q) const noexcept;
  double mean() const noexcept { return count_ ? sum_ / static_cast<double>(count_) : 0.0; }
  double max() const noexcept { return max_; }
  /// Standard deviation of the samples [us].
  double stddev() const noexcept;

 private:
  std::vector<std::uint64_t> bins_;  // bins_.back() is the overflow bin
  std::uint64_t count_ = 0;
  double sum_ = 0.0, sum_sq_ = 0.0, max_ = 0.0;
};

}  // namespace twr::core
