// The scenario of twr-bench scale sized by scale_circle_radius: a chain of N robots on
// the sized circle runs its whole duration without two robots closer than two radii (the
// offline runner, the live processes' core code); on the bench's former fixed 3 m circle
// a long chain does not.
#include "bench/twr_bench/scale_plan.hpp"

#include <gtest/gtest.h>

#include "cli/convoy_flags.hpp"
#include "core/controllers.hpp"
#include "sim_world/offline.hpp"

namespace {

twr::sim::Proximity closest(int followers, double radius, double duration) {
  const twr::core::Spacing spacing{};  // the follower's defaults: d0 0.5 m, gap 0.5 s
  twr::sim::Scenario s = twr::sim::line_scenario(
      followers, spacing.d0, twr::core::CircleProfile{1.0, radius}, duration, spacing);
  s.leader_start_accel = twr::cli::kDefaultStartAccel;
  twr::sim::OfflineOptions o;
  o.dt = 0.01;
  return twr::sim::run_offline(s, twr::core::paper_controller("2c"), o,
                               [](const twr::sim::Row&) {});
}

// Repetitions cycle through the same domains: each run's log must still be its own.
TEST(ScalePlan, RunTagsAreUniqueOverRepetitionsOnOneDomain) {
  using twr::bench::scale_run_tag;
  EXPECT_NE(scale_run_tag(16, "default", 3, 1, 116), scale_run_tag(16, "default", 3, 3, 116));
  EXPECT_NE(scale_run_tag(16, "default", 2, 1, 116), scale_run_tag(16, "shm", 2, 1, 116));
  EXPECT_EQ(scale_run_tag(16, "", 1, 1, 80), "scale-n16-d80");  // one run: the former name
}

TEST(ScalePlan, ChainLengthCountsEveryGapAtSpeed) {
  EXPECT_DOUBLE_EQ(twr::bench::chain_length_m(250, 0.5, 0.5, 1.0), 250.0);
  EXPECT_DOUBLE_EQ(twr::bench::chain_length_m(0, 0.5, 0.5, 1.0), 0.0);
  EXPECT_GE(twr::bench::scale_circle_radius(1, 0.5, 0.5, 1.0, 1.0, 0.15), 3.0);
}

TEST(ScalePlan, ASizedChainRunsWithoutOverlap) {
  const twr::core::Spacing spacing{};
  const double robot_radius = twr::core::kDefaultRobotRadius;
  for (int n : {16, 32, 100, 250}) {
    for (double duration : {10.0, 30.0}) {
      if (n > 32 && duration > 10.0) continue;  // every pair at every step: keep the test fast
      const double r = twr::bench::scale_circle_radius(n, spacing.d0, spacing.gap_s, 1.0, duration,
                                                       robot_radius);
      const twr::sim::Proximity p = closest(n, r, duration);
      EXPECT_GE(p.min_distance, 2.0 * robot_radius)
          << n << " followers on a " << r << " m circle for " << duration << " s: robots " << p.a
          << " and " << p.b << " at t = " << p.t;
    }
  }
}

TEST(ScalePlan, AChainLongerThanTheCircleCollides) {
  // The bench's former fixed circle (3 m) with 32 followers for 30 s: the leader reaches
  // the tail; the check above would see it.
  const twr::sim::Proximity p = closest(32, 3.0, 30.0);
  EXPECT_LT(p.min_distance, 2.0 * twr::core::kDefaultRobotRadius);
}

}  // namespace
