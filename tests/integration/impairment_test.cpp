// Injected input delay, jitter and loss on live convoys: deterministic in lockstep (equal
// to the offline runner byte for byte), on the wall clock in real time; and loss on the
// real RTPS path through Fast DDS's test UDP transport. Judged from the world's recording
// (errors to the true reference rebuilt from it) and the monitor's report.

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <string>

#include "convoy_fixture.hpp"
#include "plot/convoy_score.hpp"
#include "plot/recording.hpp"

namespace twr::test {
namespace {

using namespace std::chrono_literals;

class Impairment : public ConvoyTest {};

// Two followers behind a figure eight, 10 s at dt 10 ms: the impaired inputs act in sim
// time, so the processes must produce the offline runner's recording exactly.
TEST_F(Impairment, LockstepWithDelayJitterAndLossEqualsOfflineByteForByte) {
  const auto dir = test_dir("impair_lockstep");
  const std::vector<std::vector<std::string>> cases{
      {"--delay", "0.05", "--jitter", "0.02", "--loss", "20", "--impair-seed", "3", "--compensate"},
      {"--delay", "0.03", "--loss", "10"},
  };
  for (std::size_t c = 0; c < cases.size(); ++c) {
    SCOPED_TRACE("case " + std::to_string(c));
    const std::vector<std::string>& impair = cases[c];
    const auto offline_csv = dir / ("offline" + std::to_string(c) + ".csv");
    {
      ProcessGroup offline(dir / ("offline" + std::to_string(c)));
      std::vector<std::string> argv{TWR_SIM_BIN, "--offline", "--scenario", "line", "--followers", "2",
                                    "--profile", "figure8", "--radius", "3", "--duration", "10", "--dt", "0.01",
                                    "--controller", "2c", "--csv", offline_csv.string()};
      argv.insert(argv.end(), impair.begin(), impair.end());
      offline.start("offline", argv);
      ASSERT_TRUE(offline.wait_all(60s));
      ASSERT_EQ(offline.exit_code("offline"), 0) << offline.report();
    }
    const auto record = dir / ("live" + std::to_string(c) + ".csv");
    ProcessGroup g(dir / ("run" + std::to_string(c)));
    std::vector<std::string> follower{"--controller", "2c"};
    follower.insert(follower.end(), impair.begin(), impair.end());
    start_convoy(g, {"--lockstep", "--scenario", "line", "--followers", "2", "--duration", "10", "--dt", "0.01",
                     "--record", record.string()},
                 {"--profile", "figure8", "--radius", "3"}, follower, 2);
    ASSERT_TRUE(g.wait_all(120s)) << g.report();
    ASSERT_EQ(g.exit_code("world"), 0) << g.report();
    const std::string expected = read_file(offline_csv);
    const std::string live = read_file(record);
    EXPECT_EQ(std::count(live.begin(), live.end(), '\n'), 1001 * 3 + 1);
    EXPECT_TRUE(live == expected) << "live recording differs from the offline run";
  }
}

// Real time, 100 Hz: a follower 100 ms behind on its inputs. Its status reports the age
// it acts on; compensating, it still converges; without, 2c is unstable at this delay
// (twr-bench sweep), so only the compensated run is judged for convergence.
TEST_F(Impairment, RealTimeDelayActsOnTheWallClockAndCompensationConverges) {
  const auto dir = test_dir("impair_realtime");
  const auto record = dir / "live.csv";
  const auto report = dir / "monitor.json";
  ProcessGroup g(dir);
  start_convoy(g, {"--scenario", "line", "--followers", "1", "--rate", "100", "--duration", "15", "--monitors", "1",
                   "--record", record.string()},
               {"--profile", "circle", "--radius", "3"}, {"--controller", "2c", "--delay", "0.1", "--compensate"}, 1);
  g.start("monitor", with_domain({TWR_MONITOR_BIN, "--headless", "--until-finished", "--json", report.string()}));
  ASSERT_TRUE(g.wait_all(90s)) << g.report();
  ASSERT_EQ(g.exit_code("world"), 0) << g.report();
  const auto score = plot::score_convoy(plot::read_recording(record.string()), core::Spacing{}, 8.0);
  ASSERT_EQ(score.followers.size(), 1u);
  std::printf("real time, 100 ms input delay, compensated: max %.4f m, rms %.4f m after 8 s\n",
              score.worst_max_error, score.worst_rms_error);
  EXPECT_LT(score.worst_max_error, 0.05);
  const auto j = nlohmann::json::parse(read_file(report));
  bool seen = false;
  for (const auto& r : j.at("robots")) {
    if (r.at("id") != 1) continue;
    seen = true;
    const double age = r.at("inputs").at("age_ms").get<double>();
    EXPECT_GT(age, 99.0);   // the injected 100 ms and the real hop
    EXPECT_LT(age, 130.0);  // plus at most a few world periods of waiting
  }
  EXPECT_TRUE(seen) << j.dump(2);
}

// 20 % of the RTPS data messages of every topic dropped at random on UDP (no shared memory,
// no data-sharing): the 5-robot convoy still completes its run; its error is reported.
TEST_F(Impairment, TwentyPercentNetworkLossFiveRobotsCompleteTheRun) {
  const auto dir = test_dir("impair_lossy_udp");
  const auto record = dir / "live.csv";
  ProcessGroup g(dir);
  start_convoy(g, {"--scenario", "line", "--followers", "4", "--rate", "100", "--duration", "15", "--transport",
                   "lossy-udp:20", "--record", record.string()},
               {"--profile", "circle", "--radius", "3", "--transport", "lossy-udp:20"},
               {"--controller", "2c", "--transport", "lossy-udp:20"}, 4);
  ASSERT_TRUE(g.wait_all(120s)) << g.report();
  ASSERT_EQ(g.exit_code("world"), 0) << g.report();
  for (int i = 1; i <= 4; ++i) EXPECT_EQ(g.exit_code("follower-" + std::to_string(i)), 0) << g.report();
  const auto rec = plot::read_recording(record.string());
  double travelled = 0.0;  // the leader moved (its commands got through)
  for (const plot::Sample& s : rec.robots.at(0).samples) travelled += std::abs(s.u) * 0.01;
  EXPECT_GT(travelled, 8.0);
  const auto score = plot::score_convoy(rec, core::Spacing{}, 8.0);
  ASSERT_EQ(score.followers.size(), 4u);
  // Reported, not bounded: it varies with where the random losses fall.
  std::printf("lossy-udp:20, 4 followers: worst max error %.4f m, rms %.4f m after 8 s\n",
              score.worst_max_error, score.worst_rms_error);
  EXPECT_TRUE(std::isfinite(score.worst_max_error));
  // The loss took effect: a step is late when its state or its command was lost. The
  // world's recording marks each robot's late steps (its "late" column).
  const std::size_t steps = rec.robots.at(0).samples.size();
  std::size_t late = 0;
  for (const plot::RobotTrack& robot : rec.robots) {
    for (const plot::Sample& s : robot.samples) {
      ASSERT_GE(s.late, 0) << "robot " << robot.id << " at t = " << s.t << ": no late column";
      late += s.late == 1;
    }
  }
  std::printf("lossy-udp:20: %zu recorded steps, %zu late robot-steps\n", steps, late);
  EXPECT_GT(late, steps * 2);  // of 5 robot-steps a step: ~0.36 late for the leader, ~0.5 for followers
}

}  // namespace
}  // namespace twr::test
