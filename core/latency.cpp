#include "core/latency.hpp"

#include <algorithm>
#include <cmath>

namespace twr::core {

LatencyHistogram::LatencyHistogram(std::uint32_t max_us) : bins_(max_us + 2, 0) {}

void LatencyHistogram::add(double us) noexcept {
  if (std::isnan(us)) return;
  us = std::max(us, 0.0);
  const double last = static_cast<double>(bins_.size() - 1);
  const auto bin = static_cast<std::size_t>(std::min(std::floor(us), last));
  ++bins_[bin];
  ++count_;
  sum_ += us;
  sum_sq_ += us * us;
  max_ = std::max(max_, us);
}

void LatencyHistogram::clear() noexcept {
  std::fill(bins_.begin(), bins_.end(), 0);
  count_ = 0;
  sum_ = sum_sq_ = max_ = 0.0;
}

double LatencyHistogram::percentile(double q) const noexcept {
  if (count_ == 0) return 0.0;
  const auto rank = static_cast<std::uint64_t>(std::ceil(std::clamp(q, 0.0, 1.0) * static_cast<double>(count_)));
  std::uint64_t seen = 0;
  for (std::size_t i = 0; i < bins_.size(); ++i) {
    seen += bins_[i];
    if (seen >= std::max<std::uint64_t>(rank, 1)) {
      return static_cast<double>(std::min(i + 1, bins_.size() - 2));  // upper edge of bin i
    }
  }
  return static_cast<double>(bins_.size() - 2);
}

double LatencyHistogram::stddev() const noexcept {
  if (count_ < 2) return 0.0;
  const double n = static_cast<double>(count_);
  const double var = (sum_sq_ - sum_ * sum_ / n) / (n - 1.0);
  return var > 0.0 ? std::sqrt(var) : 0.0;
}

}  // namespace twr::core
