#include "core/unicycle.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace twr::core {
namespace {

TEST(IntegrateExact, StraightLine) {
  // r = 0, u = 2 m/s for 0.5 s along psi = pi/2: one metre up the y-axis.
  const Posture p = integrate_exact({1.0, 1.0, kPi / 2.0}, {2.0, 0.0}, 0.5);
  EXPECT_NEAR(p.x, 1.0, 1e-15);
  EXPECT_NEAR(p.y, 2.0, 1e-15);
  EXPECT_NEAR(p.psi, kPi / 2.0, 1e-15);
}

TEST(IntegrateExact, QuarterCircleInOneStep) {
  // u = 1, r = 1 from the origin facing +x: a circle of radius 1 about (0, 1). After
  // pi/2 s the robot is at (sin(pi/2), 1 - cos(pi/2)) = (1, 1) facing +y.
  const Posture p = integrate_exact({0.0, 0.0, 0.0}, {1.0, 1.0}, kPi / 2.0);
  EXPECT_NEAR(p.x, 1.0, 1e-12);
  EXPECT_NEAR(p.y, 1.0, 1e-12);
  EXPECT_NEAR(p.psi, kPi / 2.0, 1e-12);
}

TEST(IntegrateExact, ManySmallStepsStayOnTheCircle) {
  // u = 0.5, r = -0.25: radius 2, clockwise, centre (0, -2) from the origin facing +x.
  // Closed form after t: x = 2 sin(0.25 t), y = -2 (1 - cos(0.25 t)), psi = -0.25 t.
  Posture p{0.0, 0.0, 0.0};
  const double dt = 0.01;
  for (int k = 0; k < 1000; ++k) p = integrate_exact(p, {0.5, -0.25}, dt);
  const double t = 10.0;
  EXPECT_NEAR(p.x, 2.0 * std::sin(0.25 * t), 1e-10);
  EXPECT_NEAR(p.y, -2.0 * (1.0 - std::cos(0.25 * t)), 1e-10);
  EXPECT_NEAR(p.psi, -0.25 * t, 1e-10);
}

TEST(IntegrateExact, TinyYawRateMatchesTheStraightLimit) {
  // r dt = 1e-9: the arc is a straight segment to 1e-18; sinc must not lose precision.
  const Posture p = integrate_exact({0.0, 0.0, 0.0}, {1.0, 1e-9}, 1.0);
  EXPECT_NEAR(p.x, 1.0, 1e-15);
  EXPECT_NEAR(p.y, 0.5e-9, 1e-18);
}

TEST(IntegrateExact, HeadingWraps) {
  // Turning in place at pi rad/s for 1.5 s: 1.5 pi -> -0.5 pi.
  const Posture p = integrate_exact({0.0, 0.0, 0.0}, {0.0, kPi}, 1.5);
  EXPECT_NEAR(p.psi, -kPi / 2.0, 1e-12);
  EXPECT_NEAR(p.x, 0.0, 1e-15);
}

TEST(IntegrateRk4, AgreesWithTheExactArcToFourthOrder) {
  // Local error of RK4 is O(dt^5): at dt = 0.1 and |r| = 1 it is below 1e-6.
  const Posture start{0.3, -0.2, 0.7};
  const Velocity v{1.0, 1.0};
  const Posture exact = integrate_exact(start, v, 0.1);
  const Posture rk4 = integrate_rk4(start, v, 0.1);
  EXPECT_NEAR(rk4.x, exact.x, 1e-6);
  EXPECT_NEAR(rk4.y, exact.y, 1e-6);
  EXPECT_NEAR(rk4.psi, exact.psi, 1e-12);  // psi' = r is integrated exactly by RK4
}

TEST(IntegrateRk4, ErrorShrinksByAboutThirtyTwoWhenTheStepHalves) {
  const Posture start{0.0, 0.0, 0.0};
  const Velocity v{1.0, 2.0};
  auto err = [&](double dt) {
    const Posture e = integrate_exact(start, v, dt);
    const Posture r = integrate_rk4(start, v, dt);
    return std::hypot(e.x - r.x, e.y - r.y);
  };
  const double ratio = err(0.2) / err(0.1);
  EXPECT_GT(ratio, 25.0);  // 2^5 = 32 for a fifth-order local error
  EXPECT_LT(ratio, 40.0);
}

}  // namespace
}  // namespace twr::core
