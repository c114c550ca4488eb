#include "core/posture.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace twr::core {
namespace {

TEST(WrapAngle, KeepsValuesInsideTheRange) {
  EXPECT_NEAR(wrap_angle(0.0), 0.0, 1e-15);
  EXPECT_NEAR(wrap_angle(1.0), 1.0, 1e-15);
  EXPECT_NEAR(wrap_angle(-3.0), -3.0, 1e-15);
}

TEST(WrapAngle, HalfOpenAtPi) {
  // pi is inside (-pi, pi]; -pi is not and maps to +pi.
  EXPECT_NEAR(wrap_angle(kPi), kPi, 1e-15);
  EXPECT_NEAR(wrap_angle(-kPi), kPi, 1e-15);
  EXPECT_GT(wrap_angle(-kPi), 0.0);
  EXPECT_NEAR(wrap_angle(3.0 * kPi), kPi, 1e-12);
}

TEST(WrapAngle, FoldsWholeTurns) {
  // 0.1 + 2 pi k -> 0.1 for any k.
  EXPECT_NEAR(wrap_angle(0.1 + 2.0 * kPi), 0.1, 1e-12);
  EXPECT_NEAR(wrap_angle(0.1 - 6.0 * kPi), 0.1, 1e-12);
  // Just across the seam: pi + 0.1 is -pi + 0.1.
  EXPECT_NEAR(wrap_angle(kPi + 0.1), -kPi + 0.1, 1e-12);
  EXPECT_NEAR(wrap_angle(-kPi - 0.1), kPi - 0.1, 1e-12);
}

TEST(WrapAngle, NonFiniteIsNan) {
  EXPECT_TRUE(std::isnan(wrap_angle(std::nan(""))));
  EXPECT_TRUE(std::isnan(wrap_angle(INFINITY)));
}

TEST(BodyFrameError, IdenticalPosturesGiveZero) {
  const PostureError e = body_frame_error({1.0, 2.0, 0.3}, {1.0, 2.0, 0.3});
  EXPECT_NEAR(e.x_e, 0.0, 1e-15);
  EXPECT_NEAR(e.y_e, 0.0, 1e-15);
  EXPECT_NEAR(e.psi_e, 0.0, 1e-15);
}

TEST(BodyFrameError, FollowerAtOriginFacingX) {
  // psi_a = 0: the body frame is the inertial frame, so the error is b - a.
  const PostureError e = body_frame_error({0.0, 0.0, 0.0}, {2.0, -1.0, 0.5});
  EXPECT_NEAR(e.x_e, 2.0, 1e-15);
  EXPECT_NEAR(e.y_e, -1.0, 1e-15);
  EXPECT_NEAR(e.psi_e, 0.5, 1e-15);
}

TEST(BodyFrameError, PaperInitialCondition) {
  // eq. (31): A at (-0.5, 1, 90 deg), B at (0, 0, 0). Inertial error (0.5, -1, -pi/2).
  // eq. (8) with cos(psi_a) = 0, sin(psi_a) = 1:
  //   x_e =  0 * 0.5 + 1 * (-1) = -1;  y_e = -1 * 0.5 + 0 * (-1) = -0.5;  psi_e = -pi/2.
  const PostureError e = body_frame_error({-0.5, 1.0, kPi / 2.0}, {0.0, 0.0, 0.0});
  EXPECT_NEAR(e.x_e, -1.0, 1e-12);
  EXPECT_NEAR(e.y_e, -0.5, 1e-12);
  EXPECT_NEAR(e.psi_e, -kPi / 2.0, 1e-12);
}

TEST(BodyFrameError, FollowerFacingBackwards) {
  // psi_a = pi: body x points along inertial -x. B one metre ahead in inertial +x is
  // behind A: x_e = cos(pi) * 1 = -1; y_e = -sin(pi) * 1 + cos(pi) * 2 = -2.
  const PostureError e = body_frame_error({0.0, 0.0, kPi}, {1.0, 2.0, kPi});
  EXPECT_NEAR(e.x_e, -1.0, 1e-12);
  EXPECT_NEAR(e.y_e, -2.0, 1e-12);
  EXPECT_NEAR(e.psi_e, 0.0, 1e-12);
}

TEST(BodyFrameError, HeadingErrorWrapsAcrossTheSeam) {
  // psi_b = -3.0, psi_a = 3.0: the raw difference -6.0 is 2 pi - 6 = 0.283 the short way.
  const PostureError e = body_frame_error({0.0, 0.0, 3.0}, {0.0, 0.0, -3.0});
  EXPECT_NEAR(e.psi_e, 2.0 * kPi - 6.0, 1e-12);
}

}  // namespace
}  // namespace twr::core
