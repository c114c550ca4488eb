// Stop-and-go chains at the default settings: the headway policy keeps every link string
// stable, and the safety filter keeps every robot clear of the one ahead, with and without
// impaired inputs, and whatever the leader does (docs/spacing.md).
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "cli/convoy_flags.hpp"
#include "sim_world/offline.hpp"

namespace twr::sim {
namespace {

// x_e is taken to the true reference: each follower's reference replayed on its target's
// true states (as twr-bench sweep scores a recording), so a follower's stale view of
// itself under loss or delay counts as the error it is, not as what it believed.
struct ChainResult {
  Proximity near;
  std::map<int, double> peak, l2;  // |x_e| peak and sqrt(sum x_e^2 dt), per follower
  std::uint64_t rows = 0;
};

ChainResult run_chain(int followers, const core::Impairment& link,
                      core::StopAndGoProfile leader = {}, const std::string& controller = "2c") {
  // The defaults of twr-sim --scenario line (and of a launched convoy).
  const core::Spacing spacing = cli::spacing(cli::SpacingFlags{});
  Scenario s = line_scenario(followers, spacing.d0, leader, 40.0, spacing);
  s.limits.max_wheel_speed = core::kDefaultWheelSpeed;
  s.limits.max_wheel_accel = core::kDefaultWheelAccel;
  OfflineOptions o;
  o.dt = 0.01;
  o.impairment = link;
  ChainResult out;
  std::vector<core::SpacingReference> truth;
  for (int i = 0; i < followers; ++i) {
    truth.emplace_back(
        spacing, core::DriveLimits{o.tracker.envelope.max_wheel_speed, s.limits.max_wheel_accel},
        1 << 14);
  }
  std::vector<Row> step(static_cast<std::size_t>(followers) + 1);
  out.near = run_offline(s, core::paper_controller(controller), o, [&](const Row& r) {
    ++out.rows;
    step[static_cast<std::size_t>(r.robot)] = r;  // robot ids 0..N, the target of i is i - 1
    if (r.robot != followers) return;             // the step's last row
    for (int i = 1; i <= followers; ++i) {
      const Row& own = step[static_cast<std::size_t>(i)];
      const Row& tgt = step[static_cast<std::size_t>(i - 1)];
      core::SpacingReference& ref = truth[static_cast<std::size_t>(i - 1)];
      ref.observe({tgt.t, tgt.pose, tgt.velocity});
      const auto at = ref.at(own.pose);
      ASSERT_TRUE(at);
      const double x_e = core::body_frame_error(own.pose, at->pose).x_e;
      out.peak[i] = std::max(out.peak[i], std::abs(x_e));
      out.l2[i] += x_e * x_e * o.dt;
    }
  });
  for (auto& [id, v] : out.l2) v = std::sqrt(v);
  return out;
}

// Every link: the peak and the L2 norm of x_e at most 5 % + 1 mm above the predecessor's.
// With both delay and random loss (uncompensated) each follower's own lost samples excite
// its own lightly damped loop (k tau = 1.1): an error of 1-2 cm that is each robot's own,
// not passed down the chain. There no follower may exceed the largest figure ahead of it by
// more than 5 % + 1 mm (L2) and 5 % + 5 mm (peak): the error does not grow down the chain.
void expect_safe_and_string_stable(const ChainResult& r, int followers, double radius, bool noisy) {
  EXPECT_GE(r.near.min_distance, 2.0 * radius)
      << "robots " << r.near.a << " and " << r.near.b << " at t = " << r.near.t;
  ASSERT_EQ(static_cast<int>(r.peak.size()), followers);
  double peak_ahead = r.peak.at(1), l2_ahead = r.l2.at(1);
  for (int i = 2; i <= followers; ++i) {
    EXPECT_LE(r.peak.at(i), noisy ? 1.05 * peak_ahead + 5e-3 : 1.05 * r.peak.at(i - 1) + 1e-3)
        << "peak |x_e|, link " << i - 1 << " -> " << i;
    EXPECT_LE(r.l2.at(i), 1.05 * (noisy ? l2_ahead : r.l2.at(i - 1)) + 1e-3)
        << "L2 of x_e, link " << i - 1 << " -> " << i;
    peak_ahead = std::max(peak_ahead, r.peak.at(i));
    l2_ahead = std::max(l2_ahead, r.l2.at(i));
  }
}

class StopAndGoChain : public ::testing::TestWithParam<std::tuple<int, double, double>> {};

TEST_P(StopAndGoChain, NeverCollidesAndIsStringStable) {
  const auto [followers, delay, loss] = GetParam();
  core::Impairment link;
  link.delay_s = delay;
  link.loss = loss;
  const ChainResult r = run_chain(followers, link);
  expect_safe_and_string_stable(r, followers, core::kDefaultRobotRadius, loss > 0.0 && delay > 0.0);
}

INSTANTIATE_TEST_SUITE_P(
    Defaults, StopAndGoChain,
    ::testing::Combine(::testing::Values(5, 20, 50), ::testing::Values(0.0, 0.1),
                       ::testing::Values(0.0, 0.2)),
    [](const auto& param_info) {
      return std::to_string(std::get<0>(param_info.param)) + "_followers_delay_" +
             std::to_string(static_cast<int>(std::get<1>(param_info.param) * 1000)) + "ms_loss_" +
             std::to_string(static_cast<int>(std::get<2>(param_info.param) * 100)) + "pct";
    });

TEST(StopAndGoChain, ALeaderBrakingAtTheWheelLimitIsSurvived) {
  // The leader's speed steps (ramps at 100 m/s^2: the world's 3 m/s^2 wheels are the limit).
  core::StopAndGoProfile harsh;
  harsh.accel = 100.0;
  harsh.speed = 1.4;
  for (const char* controller : {"2c", "1a", "3c"}) {
    const ChainResult r = run_chain(20, {}, harsh, controller);
    EXPECT_GE(r.near.min_distance, 2.0 * core::kDefaultRobotRadius) << controller;
  }
}

TEST(StopAndGoChain, ThePathDelayPolicyCollidesWhereTheHeadwayPolicyDoesNot) {
  // The earlier policy, kept for comparison, at its old defaults (1 s, 0.5 m): it collides
  // without the safety filter (the failure the headway policy removes) ...
  Scenario s = line_scenario(5, 0.5, core::StopAndGoProfile{}, 40.0,
                             {1.0, 0.5, core::SpacingPolicy::kPathDelay});
  s.limits.max_wheel_speed = core::kDefaultWheelSpeed;
  s.limits.max_wheel_accel = core::kDefaultWheelAccel;
  s.safety = false;
  OfflineOptions o;
  o.dt = 0.01;
  EXPECT_LT(run_offline(s, core::paper_controller("2c"), o, [](const Row&) {}).min_distance, 0.3);
  // ... and the safety filter alone keeps it clear.
  s.safety = true;
  EXPECT_GE(run_offline(s, core::paper_controller("2c"), o, [](const Row&) {}).min_distance, 0.3);
}

}  // namespace
}  // namespace twr::sim
