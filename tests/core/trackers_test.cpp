#include "core/trackers.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "core/controllers.hpp"

namespace twr::core {
namespace {

using ::testing::HasSubstr;

const PoleSpec k2c{0.1, 0.7, 10.0, 1.0};  // K = [10 0 0; 0 100 14]

LasConfig las(const PoleSpec& poles) {
  LasConfig c;
  c.poles = poles;
  return c;
}

GasConfig gas(const GasGains& gains) {
  GasConfig c;
  c.gains = gains;
  return c;
}

TEST(LasTracker, AppliesEq33AtAHandPickedError) {
  // Given 2c and e = (0.1, 0.02, -0.05), reference (1, 0.5):
  //   u_a = 1 + 10 * 0.1 = 2
  //   r_a = 0.5 + 100 * 0.02 + 14 * (-0.05) = 0.5 + 2 - 0.7 = 1.8
  const LasTracker t(las(k2c));
  const auto cmd = t.command({0.1, 0.02, -0.05}, {1.0, 0.5});
  ASSERT_TRUE(cmd);
  EXPECT_NEAR(cmd->u, 2.0, 1e-12);
  EXPECT_NEAR(cmd->r, 1.8, 1e-12);
}

TEST(LasTracker, ZeroErrorPassesTheReferenceThrough) {
  const LasTracker t(las(k2c));
  const auto cmd = t.command({0.0, 0.0, 0.0}, {0.7, -0.3});
  ASSERT_TRUE(cmd);
  EXPECT_NEAR(cmd->u, 0.7, 1e-15);
  EXPECT_NEAR(cmd->r, -0.3, 1e-15);
}

TEST(LasTracker, ScheduledK22FollowsTheReferenceSpeedWithAFloorAndSign) {
  // omega_n^2 = 100: k22 = 100 / u_b above the floor, 100 / 0.2 = 500 below it, and
  // negative when reversing so that u_b k22 = 100 > 0 (eq. 30).
  LasConfig c = las(k2c);
  c.schedule = GainSchedule::kScheduled;
  c.u_floor = 0.2;
  const LasTracker t(c);
  EXPECT_NEAR(t.gains_at(2.0).k22, 50.0, 1e-12);
  EXPECT_NEAR(t.gains_at(0.5).k22, 200.0, 1e-12);
  EXPECT_NEAR(t.gains_at(0.05).k22, 500.0, 1e-12);
  EXPECT_NEAR(t.gains_at(0.0).k22, 500.0, 1e-12);
  EXPECT_NEAR(t.gains_at(-0.5).k22, -200.0, 1e-12);
  EXPECT_NEAR(t.gains_at(-0.5).k11, 10.0, 1e-12);  // k11 and k23 do not depend on u_b
  EXPECT_NEAR(t.gains_at(-0.5).k23, 14.0, 1e-12);
  // Fixed gains ignore u_b.
  EXPECT_NEAR(LasTracker(las(k2c)).gains_at(0.05).k22, 100.0, 1e-12);
}

TEST(LasTracker, NonFiniteInputGivesNoCommand) {
  const LasTracker t(las(k2c));
  EXPECT_FALSE(t.command({NAN, 0.0, 0.0}, {1.0, 0.0}));
  EXPECT_FALSE(t.command({0.0, 0.0, 0.0}, {INFINITY, 0.0}));
  EXPECT_FALSE(t.command({0.0, 0.0, 0.0}, {1.0, NAN}));
}

TEST(LasTracker, RejectsBadConfigByName) {
  LasConfig c = las(k2c);
  c.u_floor = 0.0;
  EXPECT_THAT([&] { LasTracker{c}; },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("u_floor")));
  c = las(k2c);
  c.envelope.max_wheel_speed = -1.0;
  EXPECT_THAT([&] { LasTracker{c}; },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("max_wheel_speed")));
}

TEST(GasTracker, AppliesEq36And37AtAHandPickedError) {
  // 3a: c0 = 10, c1 = 5, c2 = 5; e = (0.2, -0.1, pi/6), reference (1, 0.3):
  //   u_a = 1 * cos(pi/6) + 5 * 0.2 = 0.866025 + 1 = 1.866025
  //   r_a = 0.3 + 10 * 1 * (-0.1) + 5 * sin(pi/6) = 0.3 - 1 + 2.5 = 1.8
  const GasTracker t(gas({10.0, 5.0, 5.0}));
  const auto cmd = t.command({0.2, -0.1, kPi / 6.0}, {1.0, 0.3});
  ASSERT_TRUE(cmd);
  EXPECT_NEAR(cmd->u, std::sqrt(3.0) / 2.0 + 1.0, 1e-12);
  EXPECT_NEAR(cmd->r, 1.8, 1e-12);
}

TEST(GasTracker, RejectsNonPositiveGainsByName) {
  EXPECT_THAT([] { GasTracker(gas({10.0, 0.0, 5.0})); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("c1 must be")));
}

TEST(Saturation, ScalesBothWheelsIntoTheEnvelopeKeepingCurvature) {
  // v_max = 1, b = 0.5: (u, r) = (1.5, 2) has wheels 1.5 +- 0.5 = (2, 1); the faster is
  // 2 = |u| + |r| b/2, so scale by 1/2 -> (0.75, 1), curvature r/u = 4/3 kept.
  const Envelope env{1.0, 0.5};
  const Velocity v = saturate({1.5, 2.0}, env);
  EXPECT_NEAR(v.u, 0.75, 1e-12);
  EXPECT_NEAR(v.r, 1.0, 1e-12);
  EXPECT_TRUE(env.contains(v));
  // Inside: unchanged.
  const Velocity inside = saturate({0.2, 0.4}, env);
  EXPECT_NEAR(inside.u, 0.2, 1e-15);
  EXPECT_NEAR(inside.r, 0.4, 1e-15);
}

TEST(Saturation, AppliesToBothLaws) {
  // A large error would ask for u_a = 1 + 10 * 5 = 51 m/s; v_max = 1.2 caps it.
  TrackerOptions o;
  o.envelope = {1.2, 0.3};
  for (const char* name : {"2c", "3c"}) {
    SCOPED_TRACE(name);
    const Tracker t(paper_controller(name), o);
    const auto cmd = t.command({5.0, -2.0, 1.0}, {1.0, 0.0});
    ASSERT_TRUE(cmd);
    EXPECT_TRUE(o.envelope.contains(*cmd)) << cmd->u << " " << cmd->r;
  }
}

TEST(PaperController, KnowsTheNineNamesAndRejectsOthers) {
  EXPECT_EQ(paper_controller_names().size(), 9u);
  for (auto n : paper_controller_names()) EXPECT_EQ(paper_controller(n).name, n);
  const GasGains g = std::get<GasGains>(paper_controller("3b").law);
  EXPECT_NEAR(g.c0, 30.0, 0.0);
  EXPECT_NEAR(g.c1, 15.0, 0.0);
  EXPECT_NEAR(g.c2, 10.0, 0.0);
  EXPECT_THAT([] { paper_controller("4a"); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("'4a' (valid: 1a")));
}

}  // namespace
}  // namespace twr::core
