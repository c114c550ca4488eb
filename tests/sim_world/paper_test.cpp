// The paper's section IV reproduced by the offline runner.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>

#include "core/controllers.hpp"
#include "sim_world/offline.hpp"
#include "sim_world/paper.hpp"

namespace twr::sim {
namespace {

constexpr double kDt = 0.001;
constexpr double kBand = 0.01;

class PaperScenario : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    for (auto name : core::paper_controller_names()) {
      PaperRun run = run_paper(std::string(name), kDt, kBand);
      run.rows.clear();
      runs_->emplace(std::string(name), run);
    }
  }
  static const PaperRun& run(const std::string& name) { return runs_->at(name); }
  static inline std::map<std::string, PaperRun>* runs_ = new std::map<std::string, PaperRun>;
};

TEST_F(PaperScenario, EveryControllerConvergesByTwoPi) {
  for (auto name : core::paper_controller_names()) {
    SCOPED_TRACE(std::string(name));
    const PaperRun& r = run(std::string(name));
    EXPECT_LT(r.x_e.final_abs, 1e-3);
    EXPECT_LT(r.y_e.final_abs, 1e-3);
    EXPECT_LT(r.psi_e.final_abs, 1e-3);
    EXPECT_FALSE(std::isnan(r.psi_e.settling_time));
  }
}

TEST_F(PaperScenario, TwoCSettlesHeadingBeforeThreeC) {
  // "the controller 2c showed faster response than the controller 3c for the psi_e".
  EXPECT_LT(run("2c").psi_e.settling_time, run("3c").psi_e.settling_time);
}

TEST_F(PaperScenario, OneAIsTheSlowestOfItsSet) {
  // First-order dominance (pole -1) against second-order dominance: 1a takes longest.
  for (const char* other : {"1b", "1c"}) {
    SCOPED_TRACE(other);
    EXPECT_GT(run("1a").x_e.settling_time, run(other).x_e.settling_time);
    EXPECT_GT(run("1a").psi_e.settling_time, run(other).psi_e.settling_time);
  }
  // Likewise 2a in the high-damping set.
  for (const char* other : {"2b", "2c"}) {
    EXPECT_GT(run("2a").x_e.settling_time, run(other).x_e.settling_time);
  }
}

TEST_F(PaperScenario, HighDampingOscillatesLessInHeading) {
  // 1c's psi_e swings back past zero (Fig. 3); 2c's barely does (Fig. 5).
  EXPECT_GT(run("1c").psi_e.iae, run("2c").psi_e.iae);
}

TEST(OfflineRunner, WritesTheRecordingColumns) {
  // 0.01 s at dt 0.005: steps 0, 1, 2 for two robots = 6 rows.
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  std::fprintf(f, "%s\n", kCsvHeader);
  int rows = 0;
  OfflineOptions o;
  o.dt = 0.005;
  o.duration = 0.01;
  run_offline(paper_scenario(1), core::paper_controller("2c"), o, [&](const Row& row) {
    write_csv_row(f, row);
    ++rows;
  });
  EXPECT_EQ(rows, 6);
  std::rewind(f);
  char line[512];
  ASSERT_NE(std::fgets(line, sizeof line, f), nullptr);
  EXPECT_STREQ(line, "t,robot,target,x,y,psi,u,r,x_e,y_e,psi_e\n");
  ASSERT_NE(std::fgets(line, sizeof line, f), nullptr);
  EXPECT_STREQ(line, "0,0,,0,0,0,0,0,,,\n");  // the leader: no target, no error
  ASSERT_NE(std::fgets(line, sizeof line, f), nullptr);
  // A at (-0.5, 1, pi/2) with error (-1, -0.5, -pi/2), eq. (31) in A's frame.
  EXPECT_STREQ(line,
               "0,1,0,-0.5,1,1.5707963267948966,0,0,-1,-0.50000000000000011,"
               "-1.5707963267948966\n");
  std::fclose(f);
}

TEST(OfflineRunner, IsDeterministic) {
  std::vector<Row> a, b;
  OfflineOptions o;
  o.duration = 1.0;
  run_offline(paper_scenario(3), core::paper_controller("3c"), o,
              [&](const Row& r) { a.push_back(r); });
  run_offline(paper_scenario(3), core::paper_controller("3c"), o,
              [&](const Row& r) { b.push_back(r); });
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.size(), 4u * 1001u);
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].pose.x, b[i].pose.x) << i;  // bit-for-bit, not merely near
    ASSERT_EQ(a[i].pose.psi, b[i].pose.psi) << i;
  }
}

TEST(OfflineRunner, RejectsBadOptions) {
  OfflineOptions o;
  o.dt = -1.0;
  EXPECT_THROW(run_offline(paper_scenario(1), core::paper_controller("2c"), o, [](const Row&) {}),
               std::invalid_argument);
  EXPECT_THROW(paper_scenario(0), std::invalid_argument);
}

}  // namespace
}  // namespace twr::sim

namespace twr::sim {
namespace {

TEST(OfflineRunner, FiveFollowersOnACircleSettleOnTheirReferences) {
  // The offline twin of the multi-process circle test: leader on R = 3 m at 1 m/s with
  // a 0.5 m/s^2 start ramp, five 2c followers, 1 s gap, 0.5 m standstill distance, world
  // wheel limits 1.5 m/s and 3 m/s^2. After 10 s every follower is within 2 cm.
  Scenario s = line_scenario(5, 0.5, core::CircleProfile{1.0, 3.0}, 20.0, {1.0, 0.5});
  s.limits.max_wheel_speed = 1.5;
  s.limits.max_wheel_accel = 3.0;
  s.leader_start_accel = 0.5;
  std::map<int, double> worst;
  const Proximity p = run_offline(s, core::paper_controller("2c"), {}, [&](const Row& r) {
    if (r.error && r.t >= 10.0) {
      worst[r.robot] = std::max(worst[r.robot], std::hypot(r.error->x_e, r.error->y_e));
    }
  });
  ASSERT_EQ(worst.size(), 5u);
  for (const auto& [id, w] : worst) EXPECT_LT(w, 0.02) << "follower " << id;
  EXPECT_GT(p.min_distance, 2.0 * s.robot_radius);
}

TEST(OfflineRunner, WithoutAStartRampTheMinPolicyKinkBreaksTheChain) {
  // The same chain with the leader at 1 m/s at once: when a follower's reference switches
  // from the d0 term to the time term, its speed drops by the leader's speed change over
  // the gap (here all of 1 m/s); with 3 m/s^2 wheels the followers overshoot and reverse,
  // and the wave grows down the chain. This pins the reason for the default ramp under the
  // path-delay policy (without the safety filter, which refuses the reversing).
  Scenario s = line_scenario(5, 0.5, core::CircleProfile{1.0, 3.0}, 20.0, {1.0, 0.5, core::SpacingPolicy::kPathDelay});
  s.limits.max_wheel_speed = 1.5;
  s.limits.max_wheel_accel = 3.0;
  s.safety = false;
  double min_u = 0.0;
  double worst_last = 0.0;
  run_offline(s, core::paper_controller("2c"), {}, [&](const Row& r) {
    if (r.robot > 0) min_u = std::min(min_u, r.velocity.u);
    if (r.robot == 5 && r.t >= 10.0) worst_last = std::max(worst_last, std::hypot(r.error->x_e, r.error->y_e));
  });
  EXPECT_LT(min_u, -0.1);       // somebody reversed
  EXPECT_GT(worst_last, 0.1);   // the last follower is still far off after 10 s
}

}  // namespace
}  // namespace twr::sim
