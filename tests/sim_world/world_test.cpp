#include "sim_world/world.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <vector>

namespace twr::sim {
namespace {

using ::testing::HasSubstr;

TEST(ApplyLimits, NoLimitsPassTheCommandThrough) {
  const core::Velocity v = apply_limits({3.0, -20.0}, {0.0, 0.0}, WheelLimits{}, 0.01);
  EXPECT_NEAR(v.u, 3.0, 0.0);
  EXPECT_NEAR(v.r, -20.0, 0.0);
}

TEST(ApplyLimits, AccelerationClampsEachWheel) {
  // b = 0.4, a_max = 2 m/s^2, dt = 0.1: each wheel may change by 0.2 m/s per step.
  // From rest, (u, r) = (1, 0) asks both wheels for +1: each gets +0.2 -> (0.2, 0).
  WheelLimits lim;
  lim.max_wheel_accel = 2.0;
  lim.track_width = 0.4;
  const core::Velocity v = apply_limits({1.0, 0.0}, {0.0, 0.0}, lim, 0.1);
  EXPECT_NEAR(v.u, 0.2, 1e-12);
  EXPECT_NEAR(v.r, 0.0, 1e-12);
  // Spin in place r = 5: wheels +-1 m/s, clamped to +-0.2 -> r = 0.4 / 0.4 = 1 rad/s.
  const core::Velocity spin = apply_limits({0.0, 5.0}, {0.0, 0.0}, lim, 0.1);
  EXPECT_NEAR(spin.u, 0.0, 1e-12);
  EXPECT_NEAR(spin.r, 1.0, 1e-12);
}

TEST(ApplyLimits, SpeedLimitKeepsCurvature) {
  // v_max = 0.5, b = 0.5: (1, 2) has fastest wheel 1 + 0.5 = 1.5 -> scale 1/3.
  WheelLimits lim;
  lim.max_wheel_speed = 0.5;
  lim.track_width = 0.5;
  const core::Velocity v = apply_limits({1.0, 2.0}, {0.0, 0.0}, lim, 0.01);
  EXPECT_NEAR(v.u, 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(v.r, 2.0 / 3.0, 1e-12);
}

TEST(World, HoldsTheLastCommandAndCountsSteps) {
  World w({{0, {0.0, 0.0, 0.0}, {}}}, 0.5);
  const std::vector<std::optional<core::Velocity>> go{core::Velocity{1.0, 0.0}};
  const std::vector<std::optional<core::Velocity>> none{std::nullopt};
  w.step(go);
  w.step(none);  // zero-order hold: keeps driving at 1 m/s
  EXPECT_EQ(w.seq(), 2u);
  EXPECT_NEAR(w.time(), 1.0, 0.0);
  EXPECT_NEAR(w.states()[0].pose.x, 1.0, 1e-15);
  EXPECT_NEAR(w.states()[0].velocity.u, 1.0, 0.0);
}

TEST(World, NonFiniteCommandBrakes) {
  World w({{0, {0.0, 0.0, 0.0}, {}}}, 0.1);
  w.step(std::vector<std::optional<core::Velocity>>{core::Velocity{1.0, 0.0}});
  w.step(std::vector<std::optional<core::Velocity>>{core::Velocity{NAN, 0.0}});
  EXPECT_NEAR(w.states()[0].velocity.u, 0.0, 0.0);
  EXPECT_NEAR(w.states()[0].pose.x, 0.1, 1e-15);  // moved in the first step only
}

TEST(World, RejectsBadInputByName) {
  EXPECT_THAT([] { World({{0, {}, {}}}, 0.0); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("dt must be")));
  EXPECT_THAT([] { World({{3, {}, {}}, {3, {}, {}}}, 0.1); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("robot id 3 appears twice")));
  WheelLimits bad;
  bad.max_wheel_accel = -1.0;
  EXPECT_THAT([&] { World({{2, {}, bad}}, 0.1); },
              ::testing::ThrowsMessage<std::invalid_argument>(
                  HasSubstr("robot 2: max_wheel_accel must be > 0 (got -1)")));
}

}  // namespace
}  // namespace twr::sim
