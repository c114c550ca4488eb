// A stopped reference: y_e is uncontrollable at u_b = 0 (eq. 11). Whatever each tracker
// does there, its commands must stay finite, inside the envelope, and die out.

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/controllers.hpp"
#include "core/unicycle.hpp"

namespace twr::core {
namespace {

struct Variant {
  const char* controller;
  GainSchedule schedule;
  double deadline;  // [s]
};

TEST(Standstill, EveryTrackerStopsFiniteAndInsideTheEnvelope) {
  // Given a reference at rest at the origin and a follower with a start error of
  // (-0.3 m, 0.1 m, 0.5 rad) in its body frame,
  // when each tracker runs on the exact kinematics at dt = 1 ms,
  // then every command is finite and inside the envelope, and |u|, |r| < 0.01 by 3 s.
  // 1a is the exception by design: its first-order pole is -1/tau = -1, so x_e and with it
  // u = k11 x_e decay like 0.3 e^-t and reach 0.01 only after ln(30) = 3.4 s; it gets 4.5 s.
  //
  // The follower's posture comes from eq. (8) solved backwards: psi_a = psi_b - psi_e = -0.5,
  // and the inertial offset b - a is the body-frame error rotated by psi_a:
  //   dx = cos(-0.5)(-0.3) - sin(-0.5)(0.1),  dy = sin(-0.5)(-0.3) + cos(-0.5)(0.1).
  const PostureError e0{-0.3, 0.1, 0.5};
  const Posture ref{0.0, 0.0, 0.0};
  const double psi_a = ref.psi - e0.psi_e;
  const double dx = std::cos(psi_a) * e0.x_e - std::sin(psi_a) * e0.y_e;
  const double dy = std::sin(psi_a) * e0.x_e + std::cos(psi_a) * e0.y_e;
  const Posture start{ref.x - dx, ref.y - dy, psi_a};
  {
    const PostureError check = body_frame_error(start, ref);
    ASSERT_NEAR(check.x_e, e0.x_e, 1e-12);
    ASSERT_NEAR(check.y_e, e0.y_e, 1e-12);
    ASSERT_NEAR(check.psi_e, e0.psi_e, 1e-12);
  }

  TrackerOptions options;
  options.envelope = {1.0, 0.3};  // 1 m/s wheels, 0.3 m track: |r| <= 6.7 rad/s
  const Variant variants[] = {
      {"2c", GainSchedule::kFixed, 3.0},     {"2c", GainSchedule::kScheduled, 3.0},
      {"2b", GainSchedule::kFixed, 3.0},     {"1c", GainSchedule::kScheduled, 3.0},
      {"3a", GainSchedule::kFixed, 3.0},     {"3c", GainSchedule::kFixed, 3.0},
      {"1a", GainSchedule::kFixed, 4.5},
  };
  for (const Variant& v : variants) {
    options.schedule = v.schedule;
    const Tracker tracker(paper_controller(v.controller), options);
    const std::string label = std::string(v.controller) +
                              (v.schedule == GainSchedule::kFixed ? " fixed" : " scheduled");
    SCOPED_TRACE(label);
    const double dt = 0.001;
    Posture a = start;
    Velocity cmd;
    const int steps = static_cast<int>(std::lround(v.deadline / dt));
    for (int k = 0; k <= steps; ++k) {
      const auto c = tracker.command(body_frame_error(a, ref), {0.0, 0.0});
      ASSERT_TRUE(c) << "no command at step " << k;
      ASSERT_TRUE(is_finite(*c));
      ASSERT_TRUE(options.envelope.contains(*c)) << "step " << k << ": " << c->u << ", " << c->r;
      cmd = *c;
      a = integrate_exact(a, cmd, dt);
    }
    EXPECT_LT(std::abs(cmd.u), 0.01);
    EXPECT_LT(std::abs(cmd.r), 0.01);
  }
}

}  // namespace
}  // namespace twr::core
