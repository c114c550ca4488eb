#include "core/metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace twr::core {
namespace {

TEST(SettlingTime, IsTheFirstSampleAfterTheLastExcursion) {
  // |e| >= 0.1 last at t = 2 (e = -0.2), so the signal is inside from t = 3 on.
  const std::vector<double> t{0, 1, 2, 3, 4};
  const std::vector<double> e{1.0, 0.05, -0.2, 0.05, 0.0};
  EXPECT_NEAR(settling_time(t, e, 0.1), 3.0, 0.0);
}

TEST(SettlingTime, StartsInsideOrNeverSettles) {
  const std::vector<double> t{0, 1, 2};
  EXPECT_NEAR(settling_time(t, std::vector<double>{0.0, 0.01, 0.0}, 0.1), 0.0, 0.0);
  EXPECT_TRUE(std::isnan(settling_time(t, std::vector<double>{0.0, 0.0, 0.5}, 0.1)));
  EXPECT_TRUE(std::isnan(settling_time({}, {}, 0.1)));
}

TEST(Overshoot, MeasuresTheExcursionAgainstTheStartingSign) {
  // Starts negative, swings to +0.3: overshoot 0.3.
  EXPECT_NEAR(overshoot(std::vector<double>{-1.0, -0.2, 0.3, 0.1, 0.0}), 0.3, 1e-15);
  // Never crosses zero: 0.
  EXPECT_NEAR(overshoot(std::vector<double>{0.0, 2.0, 1.0, 0.0}), 0.0, 0.0);
}

TEST(Iae, IntegratesAbsoluteValueWithExactZeroCrossings) {
  // e from 1 to -1 over one second crosses zero at 0.5: two triangles of area 0.25.
  EXPECT_NEAR(iae(std::vector<double>{0.0, 1.0}, std::vector<double>{1.0, -1.0}), 0.5, 1e-15);
  // Constant 2 over 3 s: 6.
  EXPECT_NEAR(iae(std::vector<double>{0, 1, 3}, std::vector<double>{2, 2, 2}), 6.0, 1e-15);
}

TEST(RmsAndMax, OnHandPickedSamples) {
  // rms of (3, -4) = sqrt((9 + 16) / 2) = sqrt(12.5)
  EXPECT_NEAR(rms(std::vector<double>{3.0, -4.0}), std::sqrt(12.5), 1e-15);
  EXPECT_NEAR(max_abs(std::vector<double>{3.0, -4.0, 1.0}), 4.0, 0.0);
  const std::vector<double> t{0, 1};
  const std::vector<double> e{3.0, -4.0};
  const ErrorMetrics m = error_metrics(t, e, 0.5);
  EXPECT_NEAR(m.final_abs, 4.0, 0.0);
  EXPECT_TRUE(std::isnan(m.settling_time));
}

}  // namespace
}  // namespace twr::core
