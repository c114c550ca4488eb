#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "core/profile.hpp"
#include "core/unicycle.hpp"

namespace twr::core {
namespace {

using ::testing::HasSubstr;

Posture drive(const LeaderProfile& p, Posture start, double t_end, double dt) {
  const int steps = static_cast<int>(std::lround(t_end / dt));
  for (int k = 0; k < steps; ++k) start = integrate_exact(start, p.at(k * dt), dt);
  return start;
}

TEST(LeaderProfile, CircleTurnsAtSpeedOverRadius) {
  // u = 1, R = 3: r = 1/3 rad/s. After a quarter lap (3 pi / 2 s) from the origin facing
  // +x the robot is at (R, R) = (3, 3) facing +y.
  const LeaderProfile p(CircleProfile{1.0, 3.0}, {}, 100.0);
  EXPECT_NEAR(p.at(5.0).r, 1.0 / 3.0, 1e-15);
  const Posture q = drive(p, {}, 1.5 * kPi, 1.5 * kPi / 3000.0);
  EXPECT_NEAR(q.x, 3.0, 1e-9);
  EXPECT_NEAR(q.y, 3.0, 1e-9);
  EXPECT_NEAR(q.psi, kPi / 2.0, 1e-9);
  EXPECT_EQ(p.name(), "circle");
}

TEST(LeaderProfile, FigureEightSwitchesAfterEachLap) {
  // R = 2, u = 1: a lap takes 4 pi s. Left for [0, 4 pi), right for [4 pi, 8 pi).
  const LeaderProfile p(FigureEightProfile{1.0, 2.0}, {}, 100.0);
  EXPECT_NEAR(p.at(1.0).r, 0.5, 1e-15);
  EXPECT_NEAR(p.at(4.0 * kPi + 0.01).r, -0.5, 1e-15);
  EXPECT_NEAR(p.at(8.0 * kPi + 0.01).r, 0.5, 1e-15);
}

TEST(LeaderProfile, StopAndGoRampsCruisesAndRests) {
  // v = 1, a = 0.5: 2 s ramps; go 5 s; stop 3 s; cycle 12 s.
  const LeaderProfile p(StopAndGoProfile{1.0, 0.5, 5.0, 3.0}, {}, 100.0);
  EXPECT_NEAR(p.at(1.0).u, 0.5, 1e-12);   // half way up the ramp
  EXPECT_NEAR(p.at(4.0).u, 1.0, 1e-12);   // cruise
  EXPECT_NEAR(p.at(8.0).u, 0.5, 1e-12);   // half way down: 7 + 1
  EXPECT_NEAR(p.at(10.0).u, 0.0, 1e-12);  // resting
  EXPECT_NEAR(p.at(13.0).u, 0.5, 1e-12);  // next cycle
}

TEST(LeaderProfile, WaypointsAreReached) {
  // From (0, 0) facing +x: straight to (2, 0), turn left 90 deg, up to (2, 1).
  WaypointProfile w;
  w.points = {{2.0, 0.0}, {2.0, 1.0}};
  w.speed = 0.5;
  w.turn_rate = 1.0;
  const LeaderProfile p(w, {}, 100.0);
  // Legs: 4 s straight, pi/2 s turning, 2 s straight: done at 6 + pi/2.
  const double dt = 0.001;
  const Posture end = drive(p, {}, 10.0, dt);
  EXPECT_NEAR(end.x, 2.0, 2e-3);
  EXPECT_NEAR(end.y, 1.0, 2e-3);
  EXPECT_NEAR(p.at(9.0).u, 0.0, 0.0);  // stopped at the last point
}

TEST(LeaderProfile, StartRampScalesSpeedAndYawRateTogether) {
  // Circle u = 1, R = 2 (r = 0.5) with a 0.5 m/s^2 ramp: at t = 1 the speed is 0.5, so
  // r = 0.25 keeps the radius; from t = 2 on the full speed.
  const LeaderProfile p(CircleProfile{1.0, 2.0}, {}, 100.0, 0.5);
  EXPECT_NEAR(p.at(1.0).u, 0.5, 1e-12);
  EXPECT_NEAR(p.at(1.0).r, 0.25, 1e-12);
  EXPECT_NEAR(p.at(3.0).u, 1.0, 0.0);
  EXPECT_NEAR(p.at(0.0).u, 0.0, 0.0);
  EXPECT_THROW(LeaderProfile(CircleProfile{}, {}, 1.0, -1.0), std::invalid_argument);
}

TEST(LeaderProfile, StartRampKeepsTimeSwitchedPaths) {
  // Waypoints (4, 0) then (4, 4) at 1 m/s with a 0.5 m/s^2 ramp: the route is the same
  // as without a ramp, only 1 s later (the ramp loses v / (2 a) = 1 s): it still ends at
  // (4, 4), not 1 m short.
  WaypointProfile w;
  w.points = {{4.0, 0.0}, {4.0, 4.0}};
  const LeaderProfile p(w, {}, 100.0, 0.5);
  const Posture end = drive(p, {}, 20.0, 0.001);
  EXPECT_NEAR(end.x, 4.0, 5e-3);
  EXPECT_NEAR(end.y, 4.0, 5e-3);
  // Figure-eight R = 2 at 1 m/s: the left lobe still closes where it started.
  const LeaderProfile f(FigureEightProfile{1.0, 2.0}, {}, 100.0, 0.5);
  const Posture lobe = drive(f, {}, 4.0 * kPi + 1.0, 0.0005);  // one lap + the ramp's 1 s
  EXPECT_NEAR(lobe.x, 0.0, 2e-3);
  EXPECT_NEAR(lobe.y, 0.0, 2e-3);
}

TEST(LeaderProfile, StopsOutsideItsDuration) {
  const LeaderProfile p(CircleProfile{}, {}, 2.0);
  EXPECT_NEAR(p.at(2.0).u, 0.0, 0.0);
  EXPECT_NEAR(p.at(-1.0).u, 0.0, 0.0);
  EXPECT_NEAR(p.at(1.9).u, 1.0, 0.0);
}

TEST(LeaderProfile, RejectsBadParametersByName) {
  EXPECT_THAT([] { LeaderProfile(CircleProfile{1.0, 0.0}, {}, 1.0); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("circle.radius")));
  EXPECT_THAT([] { LeaderProfile(StopAndGoProfile{1.0, -2.0, 1.0, 1.0}, {}, 1.0); },
              ::testing::ThrowsMessage<std::invalid_argument>(
                  HasSubstr("stop-and-go.accel must be finite and > 0 (got -2)")));
  EXPECT_THAT([] { LeaderProfile(WaypointProfile{}, {}, 1.0); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("empty")));
  EXPECT_THAT([] { LeaderProfile(CircleProfile{}, {}, -1.0); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("duration")));
}

}  // namespace
}  // namespace twr::core
