#include "core/safety.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace twr::core {
namespace {

SafetyInput behind(double centre_gap, double target_speed, double response = 0.01) {
  return {{0.0, 0.0, 0.0}, {centre_gap, 0.0, 0.0}, target_speed, response, 0.01};
}

TEST(SafetyFilter, PassesACommandWhileTheGapIsLarge) {
  const SafetyConfig c;
  const SafetyOutput out = safety_filter({1.0, 0.2}, behind(1.0, 1.0), c);
  EXPECT_FALSE(out.bound);
  EXPECT_EQ(out.command.u, 1.0);
  EXPECT_EQ(out.command.r, 0.2);
  EXPECT_GT(out.cap, 1.0);
}

TEST(SafetyFilter, CapsSoThatTheFollowerStopsMinGapBehindAStoppedTarget) {
  const SafetyConfig c;  // radius 0.15, min gap 0.1, 3 m/s^2
  const double gap = 0.7;
  const SafetyOutput out = safety_filter({1.5, 0.3}, behind(gap, 0.0), c);
  ASSERT_TRUE(out.bound);
  const double u = out.command.u;
  EXPECT_LT(u, 1.5);
  // Moving at u for the response time, then braking at 3 m/s^2, ends exactly min_gap short.
  EXPECT_NEAR(u * 0.01 + u * u / (2 * 3.0), gap - 0.3 - 0.1, 1e-12);
  EXPECT_NEAR(out.command.r / out.command.u, 0.3 / 1.5, 1e-12);  // same curvature
}

TEST(SafetyFilter, CountsTheTargetsOwnBrakingRun) {
  const SafetyConfig c;
  const double stopped = safety_filter({5.0, 0.0}, behind(0.9, 0.0), c).command.u;
  const double moving = safety_filter({5.0, 0.0}, behind(0.9, 1.0), c).command.u;
  EXPECT_GT(moving, stopped);
}

TEST(SafetyFilter, BrakesWhenTooCloseAndNeverReverses) {
  const SafetyConfig c;
  const SafetyOutput touching = safety_filter({1.0, 0.5}, behind(0.35, 0.0), c);
  EXPECT_TRUE(touching.bound);
  EXPECT_EQ(touching.command.u, 0.0);
  EXPECT_EQ(touching.command.r, 0.0);
  const SafetyOutput reverse = safety_filter({-0.5, 0.4}, behind(2.0, 0.0), c);
  EXPECT_TRUE(reverse.bound);
  EXPECT_EQ(reverse.command.u, 0.0);
  EXPECT_EQ(reverse.command.r, 0.4);  // turning in place moves nobody
}

TEST(SafetyFilter, ATargetBehindOrBesideDoesNotCap) {
  const SafetyConfig c;
  SafetyInput in = behind(-0.4, 0.0);
  EXPECT_FALSE(safety_filter({1.0, 0.0}, in, c).bound);
  in.target = {0.0, 0.4, 0.0};
  EXPECT_FALSE(safety_filter({1.0, 0.0}, in, c).bound);
}

TEST(SafetyFilter, LongerResponseCapsHarder) {
  const SafetyConfig c;
  EXPECT_GT(safety_filter({5.0, 0.0}, behind(1.0, 0.0, 0.01), c).command.u,
            safety_filter({5.0, 0.0}, behind(1.0, 0.0, 0.11), c).command.u);
}

TEST(SafetyFilter, DisabledChangesNothing) {
  SafetyConfig c;
  c.enabled = false;
  const SafetyOutput out = safety_filter({1.0, 0.0}, behind(0.3, 0.0), c);
  EXPECT_FALSE(out.bound);
  EXPECT_EQ(out.command.u, 1.0);
}

TEST(SafetyFilter, ValidateNamesTheField) {
  SafetyConfig c;
  c.own_brake = 0.0;
  try {
    c.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("own_brake"), std::string::npos);
  }
  c = {};
  c.min_gap = -1.0;
  EXPECT_THROW(c.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace twr::core
