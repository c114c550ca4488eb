#include "core/profile.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/unicycle.hpp"

namespace twr::core {
namespace {

TEST(PaperProfile, TurnsLeftThenRightAtOneMetrePerSecond) {
  EXPECT_NEAR(paper_profile(0.0).u, 1.0, 0.0);
  EXPECT_NEAR(paper_profile(0.0).r, 1.0, 0.0);
  EXPECT_NEAR(paper_profile(1.0).r, 1.0, 0.0);
  EXPECT_NEAR(paper_profile(4.0).r, -1.0, 0.0);
  EXPECT_NEAR(paper_profile(4.0).u, 1.0, 0.0);
}

TEST(PaperProfile, SwitchesAtPi) {
  // Held over [t, t + dt): the last sample before pi still turns left, pi itself turns right.
  EXPECT_NEAR(paper_profile(std::nextafter(kPi, 0.0)).r, 1.0, 0.0);
  EXPECT_NEAR(paper_profile(kPi).r, -1.0, 0.0);
}

TEST(PaperProfile, StopsAfterTwoPiAndBeforeZero) {
  EXPECT_NEAR(paper_profile(std::nextafter(2.0 * kPi, 0.0)).u, 1.0, 0.0);
  EXPECT_NEAR(paper_profile(2.0 * kPi).u, 0.0, 0.0);
  EXPECT_NEAR(paper_profile(2.0 * kPi).r, 0.0, 0.0);
  EXPECT_NEAR(paper_profile(-0.1).u, 0.0, 0.0);
  EXPECT_NEAR(paper_profile(NAN).u, 0.0, 0.0);
}

TEST(PaperProfile, DrawsAnSOfTwoHalfCircles) {
  // Left half circle of radius 1 about (0, 1): at pi the robot is at (0, 2) facing -x.
  // Right half circle about (0, 3): at 2 pi it is at (0, 4) facing +x again.
  Posture p{0.0, 0.0, 0.0};
  const double dt = kPi / 1000.0;  // the switch falls exactly on a step
  for (int k = 0; k < 1000; ++k) p = integrate_exact(p, paper_profile(k * dt), dt);
  EXPECT_NEAR(p.x, 0.0, 1e-9);
  EXPECT_NEAR(p.y, 2.0, 1e-9);
  EXPECT_NEAR(std::abs(p.psi), kPi, 1e-9);
  for (int k = 1000; k < 2000; ++k) {
    // Sample just inside each step so that rounding of k dt cannot cross the switch.
    p = integrate_exact(p, paper_profile((k + 0.5) * dt), dt);
  }
  EXPECT_NEAR(p.x, 0.0, 1e-9);
  EXPECT_NEAR(p.y, 4.0, 1e-9);
  EXPECT_NEAR(p.psi, 0.0, 1e-9);
}

}  // namespace
}  // namespace twr::core
