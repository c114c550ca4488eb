// Multi-process lockstep convoys: twr-sim --lockstep, twr-leader and twr-followers as
// separate processes on this test's own DDS domain. Results are judged from the world's
// sim-time recording, never from sleeps.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "convoy_fixture.hpp"

namespace twr::test {
namespace {

using namespace std::chrono_literals;

class Lockstep : public ConvoyTest {
 protected:
  // Starts a lockstep convoy and waits for it.
  void run_convoy(ProcessGroup& g, std::vector<std::string> world_args,
                  const std::vector<std::string>& leader_args,
                  const std::vector<std::string>& follower_args, int followers,
                  std::chrono::milliseconds timeout) {
    world_args.insert(world_args.begin(), "--lockstep");
    start_convoy(g, world_args, leader_args, follower_args, followers);
    ASSERT_TRUE(g.wait_all(timeout)) << "convoy did not finish in time\n" << g.report();
  }
};

TEST_F(Lockstep, PaperRunEqualsOfflineByteForByteTwice) {
  const auto dir = test_dir("lockstep_paper");
  ASSERT_NO_FATAL_FAILURE(write_offline_paper(dir));
  const std::string expected = read_file(dir / "offline.csv");
  ASSERT_GT(expected.size(), 100000u);
  for (int run = 0; run < 2; ++run) {
    SCOPED_TRACE("run " + std::to_string(run));
    const auto record = dir / ("live" + std::to_string(run) + ".csv");
    ProcessGroup g(dir / ("run" + std::to_string(run)));
    run_convoy(g, {"--scenario", "paper", "--record", record.string()}, {"--profile", "paper"},
               {"--controller", "2c", "--gap-s", "0", "--d0", "0"}, 1, 120s);
    ASSERT_EQ(g.exit_code("world"), 0) << g.report();
    EXPECT_EQ(g.exit_code("leader"), 0) << g.report();
    EXPECT_EQ(g.exit_code("follower-1"), 0) << g.report();
    const std::string live = read_file(record);
    // 6284 steps (0..6283) x 2 robots + header.
    EXPECT_EQ(std::count(live.begin(), live.end(), '\n'), 6284 * 2 + 1);
    EXPECT_TRUE(live == expected) << "live recording differs from the offline run";
  }
}

TEST_F(Lockstep, FiveFollowersOnACircleKeepTheirReferences) {
  // Leader on a circle of radius 3 m at 1 m/s; followers 2c with a 1 s gap and 0.5 m
  // standstill distance start at rest 0.5 m apart, so each must fall back to the 1 m a
  // 1 s gap means at 1 m/s. After 10 s every follower is within 2 cm of its reference.
  const auto dir = test_dir("lockstep_circle");
  const auto record = dir / "live.csv";
  ProcessGroup g(dir);
  run_convoy(g,
             {"--scenario", "line", "--followers", "5", "--line-spacing", "0.5", "--duration", "20",
              "--record", record.string()},
             {"--profile", "circle", "--radius", "3", "--speed", "1"},
             {"--controller", "2c", "--gap-s", "1", "--d0", "0.5"}, 5, 240s);
  ASSERT_EQ(g.exit_code("world"), 0) << g.report();  // 3 would be a collision
  const Record rec = parse_record(read_file(record));
  ASSERT_EQ(rec.robots.size(), 6u);
  double min_distance = INFINITY;
  const std::size_t steps = rec.robots.at(0).size();
  ASSERT_EQ(steps, 20001u);
  for (std::size_t k = 0; k < steps; ++k) {
    for (int a = 0; a < 6; ++a) {
      for (int b = a + 1; b < 6; ++b) {
        const auto& p = rec.robots.at(a)[k];
        const auto& q = rec.robots.at(b)[k];
        min_distance = std::min(min_distance, std::hypot(p.x - q.x, p.y - q.y));
      }
    }
  }
  EXPECT_GT(min_distance, 0.3) << "two robots of radius 0.15 m touched";
  for (int i = 1; i <= 5; ++i) {
    double worst = 0.0;
    for (const auto& s : rec.robots.at(i)) {
      if (s.t >= 10.0) worst = std::max(worst, std::hypot(s.x_e, s.y_e));
    }
    EXPECT_LT(worst, 0.02) << "follower " << i << " strays " << worst << " m after 10 s";
  }
  // The chain actually drives the circle: the last follower is far from its start.
  const auto& last = rec.robots.at(5).back();
  EXPECT_GT(std::hypot(last.x - (-2.5), last.y), 1.0);
}

TEST_F(Lockstep, TwelveProcessesDiscoverEachOtherAndRun500Steps) {
  // Leader + 11 followers + the world: 13 participants. The world steps only once every
  // state and command endpoint has matched, so finishing 500 steps proves full discovery.
  const auto dir = test_dir("lockstep_twelve");
  const auto record = dir / "live.csv";
  ProcessGroup g(dir);
  run_convoy(
      g,
      {"--scenario", "line", "--followers", "11", "--duration", "0.5", "--record", record.string()},
      {"--profile", "circle", "--radius", "5"}, {"--controller", "2c"}, 11, 180s);
  ASSERT_EQ(g.exit_code("world"), 0) << g.report();
  for (int i = 1; i <= 11; ++i) EXPECT_EQ(g.exit_code("follower-" + std::to_string(i)), 0);
  EXPECT_EQ(g.exit_code("leader"), 0);
  const Record rec = parse_record(read_file(record));
  EXPECT_EQ(rec.robots.size(), 12u);
  EXPECT_EQ(rec.rows, 501u * 12u);
}

// --state-batch (one twr/world/states sample per step) changes how states travel, not
// what they are: the paper run still equals the offline one byte for byte.
TEST_F(Lockstep, BatchedStatesPaperRunEqualsOfflineByteForByte) {
  const auto dir = test_dir("lockstep_batch_paper");
  ASSERT_NO_FATAL_FAILURE(write_offline_paper(dir));
  const std::string expected = read_file(dir / "offline.csv");
  ASSERT_GT(expected.size(), 100000u);
  const auto record = dir / "live.csv";
  ProcessGroup g(dir / "run");
  run_convoy(g, {"--scenario", "paper", "--record", record.string(), "--state-batch"},
             {"--profile", "paper", "--state-batch"},
             {"--controller", "2c", "--gap-s", "0", "--d0", "0", "--state-batch"}, 1, 120s);
  ASSERT_EQ(g.exit_code("world"), 0) << g.report();
  EXPECT_EQ(g.exit_code("leader"), 0) << g.report();
  EXPECT_EQ(g.exit_code("follower-1"), 0) << g.report();
  const std::string live = read_file(record);
  EXPECT_EQ(std::count(live.begin(), live.end(), '\n'), 6284 * 2 + 1);
  EXPECT_TRUE(live == expected) << "batched live recording differs from the offline run";

  // The launcher's --state-batch (world.state_batch) reaches every child, and its monitor
  // still hears every robot.
  const auto out = dir / "convoy";
  ProcessGroup launched(dir / "launcher");
  launched.start(
      "convoy", {TWR_CONVOY_BIN, "run", "--lockstep", "--followers", "2", "--duration", "1",
                 "--state-batch", "--force", "--domain", test_domain(), "--out-dir", out.string()});
  ASSERT_TRUE(launched.wait_all(120s)) << launched.report();
  ASSERT_EQ(launched.exit_code("convoy"), 0) << launched.report();
  for (const char* child : {"world", "leader", "follower-1", "follower-2", "monitor"}) {
    const std::string log = read_file(out / "logs" / (std::string(child) + ".log"));
    EXPECT_NE(log.substr(0, log.find('\n')).find(" --state-batch"), std::string::npos)
        << child << ": " << log.substr(0, log.find('\n'));
  }
  const nlohmann::json summary = nlohmann::json::parse(read_file(out / "summary.json"));
  EXPECT_EQ(summary["states"], "batched states on twr/world/states (world.state_batch true)");
  ASSERT_EQ(summary["robots"].size(), 3u) << summary.dump(2);
  for (const auto& r : summary["robots"])
    EXPECT_GT(r["states_received"].get<double>(), 0) << r.dump();
}

// Four followers with state noise (the same draws in the same order): the batched run's
// recording equals the per-robot-topic run's byte for byte, and a monitor reading the
// batch sees every robot's states, none dropped. The per-robot topics stay for tools: a
// second monitor without --state-batch, which the world does not wait for, reads them in
// the batched run too.
TEST_F(Lockstep, BatchedStatesEqualPerRobotTopicsAndTheMonitorSeesEveryRobot) {
  const auto dir = test_dir("lockstep_batch_line");
  std::string recorded[2];
  for (int batch = 0; batch < 2; ++batch) {
    SCOPED_TRACE(batch ? "batch" : "per-robot topics");
    const std::string name = batch ? "batch" : "topics";
    const auto record = dir / (name + ".csv");
    const auto report = dir / (name + ".json");
    std::vector<std::string> world{
        "--scenario",  "line",         "--followers", "4",    "--duration", "2",
        "--noise-pos", "0.01",         "--noise-psi", "0.01", "--monitors", "1",
        "--record",    record.string()};
    std::vector<std::string> leader{"--profile", "circle", "--radius", "3"};
    std::vector<std::string> follower{"--controller", "2c"};
    std::vector<std::string> monitor{TWR_MONITOR_BIN, "--headless", "--until-finished", "--json",
                                     report.string()};
    if (batch) {
      for (auto* argv : {&world, &leader, &follower, &monitor}) argv->push_back("--state-batch");
    }
    ProcessGroup g(dir / name);
    g.start("monitor", with_domain(monitor));
    const auto tool_report = dir / (name + "-tool.json");
    if (batch) {
      g.start("tool", with_domain({TWR_MONITOR_BIN, "--headless", "--until-finished", "--json",
                                   tool_report.string()}));
    }
    run_convoy(g, world, leader, follower, 4, 180s);
    ASSERT_EQ(g.exit_code("world"), 0) << g.report();
    ASSERT_EQ(g.exit_code("monitor"), 0) << g.report();
    recorded[batch] = read_file(record);
    const Record rec = parse_record(recorded[batch]);
    EXPECT_EQ(rec.rows, 2001u * 5u);
    for (const auto& file : batch ? std::vector{report, tool_report} : std::vector{report}) {
      SCOPED_TRACE(file.filename().string());
      if (file == tool_report) {
        ASSERT_EQ(g.exit_code("tool"), 0) << g.report();
      }
      const nlohmann::json j = nlohmann::json::parse(read_file(file));
      ASSERT_EQ(j["robots"].size(), 5u);
      for (const auto& r : j["robots"]) {
        SCOPED_TRACE("robot " + r["id"].dump());
        // The tool is not waited for: it may match a few steps late.
        EXPECT_GT(r["states"].get<double>(), file == tool_report ? 0.0 : 100.0);
        EXPECT_EQ(r["bad_samples"].get<double>(), 0.0);
        EXPECT_EQ(r["last_state"]["seq"].get<double>(), 2000.0);
      }
    }
  }
  EXPECT_TRUE(recorded[0] == recorded[1]) << "the batched run differs from the per-robot-topic run";
}

}  // namespace
}  // namespace twr::test
