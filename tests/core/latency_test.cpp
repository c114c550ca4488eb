#include "core/latency.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace twr::core {
namespace {

TEST(LatencyHistogram, PercentilesOnHandPickedSamples) {
  // 100 samples 0.5, 1.5, ..., 99.5 us: one per 1 us bin. The median's bin is [49, 50):
  // its upper edge 50; p99 -> bin [98, 99) -> 99; mean 50.
  LatencyHistogram h(1000);
  for (int i = 0; i < 100; ++i) h.add(i + 0.5);
  EXPECT_EQ(h.count(), 100u);
  EXPECT_NEAR(h.percentile(0.5), 50.0, 0.0);
  EXPECT_NEAR(h.percentile(0.99), 99.0, 0.0);
  EXPECT_NEAR(h.mean(), 50.0, 1e-12);
  EXPECT_NEAR(h.max(), 99.5, 0.0);
  // Sample standard deviation of 100 equally spaced values 1 apart: sqrt(100 * 101 / 12).
  EXPECT_NEAR(h.stddev(), std::sqrt(100.0 * 101.0 / 12.0), 1e-9);
}

TEST(LatencyHistogram, OverflowAndNegativeSamples) {
  LatencyHistogram h(10);
  h.add(-5.0);   // counts as 0
  h.add(500.0);  // overflow: percentiles report the histogram's top, 10
  EXPECT_NEAR(h.percentile(0.0), 1.0, 0.0);
  EXPECT_NEAR(h.percentile(1.0), 10.0, 0.0);
  EXPECT_NEAR(h.max(), 500.0, 0.0);
  h.clear();
  EXPECT_EQ(h.count(), 0u);
  EXPECT_NEAR(h.percentile(0.5), 0.0, 0.0);
}

}  // namespace
}  // namespace twr::core
