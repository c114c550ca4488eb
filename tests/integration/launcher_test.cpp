// twr-convoy end to end: a YAML run with its summary, Ctrl-C, a failing child, bad YAML,
// a busy domain, TWR_DOMAIN, and an earlier run's directory.

#include <signal.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "comm/participant.hpp"
#include "convoy_fixture.hpp"

namespace twr::test {
namespace {

using namespace std::chrono_literals;

class Launcher : public ConvoyTest {
 protected:
  std::filesystem::path write(const std::filesystem::path& dir, const std::string& text) {
    const auto path = dir / "convoy.yaml";
    std::ofstream(path) << text;
    return path;
  }
  // Processes of this test's domain still alive (their argv has "--domain <ours>").
  static int live_children() {
    const std::string cmd = "pgrep -f -- 'twr-[a-z]+ .*--domain " + test_domain() + "( |$)' >/dev/null";
    return std::system(cmd.c_str()) == 0 ? 1 : 0;
  }
};

TEST_F(Launcher, YamlRunInLockstepWithItsSummary) {
  const auto dir = test_dir("launch_yaml");
  const auto yaml = write(dir, R"(# two followers on a circle, lockstep
world: {mode: lockstep, duration_s: 8, scenario: line, line_spacing_m: 0.5}
leader: {profile: circle, radius: 3, speed: 1}
followers: {count: 2, controller: 2c, gap_s: 1, d0: 0.5}
)");
  ProcessGroup g(dir / "proc");
  g.start("convoy", {TWR_CONVOY_BIN, "run", yaml.string(), "--domain", test_domain(), "--out-dir",
                     (dir / "out").string()});
  ASSERT_TRUE(g.wait_all(180s)) << g.report();
  ASSERT_EQ(g.exit_code("convoy"), 0) << g.report();
  const std::string out = g.log("convoy");
  EXPECT_NE(out.find("[world] twr-sim:"), std::string::npos) << out;  // prefixed lines
  EXPECT_NE(out.find("robot target  converged_at"), std::string::npos) << out;  // the table
  const nlohmann::json j = nlohmann::json::parse(read_file(dir / "out" / "summary.json"));
  EXPECT_EQ(j["steps"], 8001);
  EXPECT_GT(j["min_distance_m"].get<double>(), 0.3);
  ASSERT_EQ(j["robots"].size(), 3u);
  for (const auto& r : j["robots"]) {
    if (r["target"] == -1) continue;
    SCOPED_TRACE(r.dump());
    EXPECT_FALSE(r["converged_at_s"].is_null());
    EXPECT_LT(r["max_error_after_m"].get<double>(), 0.05);
    EXPECT_LT(r["rms_error_after_m"].get<double>(), r["max_error_after_m"].get<double>() + 1e-12);
    // The monitor reads best-effort, keep-last 1 (the newest state is what it shows), and no
    // one waits for it: on a busy machine it misses some of the thousands of states a
    // second a lockstep run makes (16 % beside a second lockstep convoy on 2 cores). It
    // must still have seen most of them.
    EXPECT_GE(r["states_received"].get<int>(), 4001);
    EXPECT_LE(r["states_received"].get<int>(), 8001);
    EXPECT_GT(r["loop"]["n"].get<int>(), 0);
    EXPECT_GT(r["state_hop"]["p99_us"].get<double>(), 0.0);  // measured at the follower
    EXPECT_GT(r["state_hop_at_monitor"]["n"].get<int>(), 0);
    EXPECT_GT(r["cmd_hop"]["n"].get<int>(), 0);
  }
  EXPECT_EQ(live_children(), 0);
}

TEST_F(Launcher, SigintStopsEveryChildAndLeavesNoSegment) {
  const auto dir = test_dir("launch_sigint");
  ProcessGroup g(dir / "proc");
  g.start("convoy", {TWR_CONVOY_BIN, "run", "--followers", "3", "--duration", "600", "--domain",
                     test_domain(), "--out-dir", (dir / "out").string()});
  // Once the world's recording holds a second of sim time (every child runs), Ctrl-C the
  // launcher only.
  ASSERT_TRUE(wait_for_recorded_time(dir / "out" / "world.csv", 1.0, 60s)) << g.report();
  g.signal("convoy", SIGINT);
  ASSERT_TRUE(g.wait_all(60s)) << g.report();
  EXPECT_EQ(g.exit_code("convoy"), 130) << g.report();
  EXPECT_EQ(live_children(), 0) << "children of the launcher still run";
  // The partial run still gets its summary.
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "summary.json")) << g.report();
}

TEST_F(Launcher, AFailingChildFailsTheLaunchAndIsNamed) {
  const auto dir = test_dir("launch_fail");
  const auto yaml = write(dir, R"(world: {mode: lockstep, duration_s: 20}
leader: {profile: circle}
followers:
  list:
    - {id: 1}
    - {id: 2, args: ["--u-floor", "-1"]}
)");
  ProcessGroup g(dir / "proc");
  g.start("convoy", {TWR_CONVOY_BIN, "run", yaml.string(), "--domain", test_domain(), "--out-dir",
                     (dir / "out").string()});
  ASSERT_TRUE(g.wait_all(90s)) << g.report();
  EXPECT_EQ(g.exit_code("convoy"), 1);
  EXPECT_NE(g.log("convoy").find("follower-2 exited with status"), std::string::npos) << g.report();
  EXPECT_EQ(live_children(), 0);
}

TEST_F(Launcher, AKilledChildIsRestartedAndItsSegmentsRemoved) {
  // Follower 2 has restart: on-failure. SIGKILL it mid-run (it cannot clean up): the
  // launcher restarts it, the run finishes, and the fixture checks that the killed
  // process's shared-memory files are gone.
  const auto dir = test_dir("launch_restart");
  const auto yaml = write(dir, R"(world: {mode: realtime, rate_hz: 100, duration_s: 7}
leader: {profile: circle, radius: 3}
followers:
  list:
    - {id: 1}
    - {id: 2, restart: on-failure}
)");
  ProcessGroup g(dir / "proc");
  g.start("convoy", {TWR_CONVOY_BIN, "run", yaml.string(), "--domain", test_domain(), "--out-dir",
                     (dir / "out").string()});
  // Mid-run: once the world's recording holds two seconds of sim time.
  ASSERT_TRUE(wait_for_recorded_time(dir / "out" / "world.csv", 2.0, 60s)) << g.report();
  ASSERT_EQ(std::system(("pkill -KILL -f -- 'twr-follower --id 2 .*--domain " + test_domain() +
                         "( |$)'").c_str()), 0);
  ASSERT_TRUE(g.wait_all(120s)) << g.report();
  EXPECT_EQ(g.exit_code("convoy"), 0) << g.report();
  const std::string out = g.log("convoy");
  EXPECT_NE(out.find("[follower-2] twr-convoy: restarting (1 of 5) after it was killed by signal 9"),
            std::string::npos) << out;
  EXPECT_NE(out.find("removed"), std::string::npos) << out;  // the killed child's files
  EXPECT_EQ(live_children(), 0);
}

TEST_F(Launcher, AWorldKilledMidRunStillGetsItsSummary) {
  // SIGKILL the world once its recording has grown (it cannot flush): the recording is
  // read up to its last complete row, the summary says how many rows were cut, and the
  // launcher names the world's signal.
  const auto dir = test_dir("launch_world_killed");
  ProcessGroup g(dir / "proc");
  g.start("convoy", {TWR_CONVOY_BIN, "run", "--followers", "2", "--rate", "200", "--duration", "600",
                     "--domain", test_domain(), "--out-dir", (dir / "out").string()});
  const auto csv = dir / "out" / "world.csv";
  const auto end = std::chrono::steady_clock::now() + 90s;
  std::error_code ec;
  while (std::chrono::steady_clock::now() < end &&
         !(std::filesystem::exists(csv, ec) && std::filesystem::file_size(csv, ec) > 200'000)) {
    std::this_thread::sleep_for(50ms);
  }
  ASSERT_EQ(std::system(("pkill -KILL -f -- 'twr-sim .*--domain " + test_domain() + "( |$)'").c_str()), 0)
      << g.report();
  ASSERT_TRUE(g.wait_all(60s)) << g.report();
  EXPECT_EQ(g.exit_code("convoy"), 1) << g.report();
  const std::string out = g.log("convoy");
  EXPECT_NE(out.find("world was killed by signal 9 (SIGKILL"), std::string::npos) << out;
  EXPECT_EQ(out.find("no summary"), std::string::npos) << out;
  EXPECT_NE(out.find("robot target  converged_at"), std::string::npos) << out;
  const nlohmann::json j = nlohmann::json::parse(read_file(dir / "out" / "summary.json"));
  ASSERT_TRUE(j.contains("cut_rows")) << j.dump();
  EXPECT_LE(j["cut_rows"].get<int>(), 1);
  if (j["cut_rows"] == 1) {
    EXPECT_NE(out.find("1 row cut at the end"), std::string::npos) << out;
  }
  EXPECT_GT(j["sim_time_s"].get<double>(), 1.0);
  EXPECT_EQ(live_children(), 0);
}

TEST_F(Launcher, ChildrenDoNotOutliveAKilledLauncher) {
  // SIGKILL the launcher (it cannot stop anything): its children are told by the kernel
  // (the parent-death signal) and end on their own. Over UDP: a SIGKILLed launcher cannot
  // remove the shared-memory files its children leave when they all end at once
  // (docs/faults.md), and this test must leave none.
  const auto dir = test_dir("launch_killed");
  ProcessGroup g(dir / "proc");
  g.start("convoy", {TWR_CONVOY_BIN, "run", "--followers", "2", "--rate", "100", "--duration", "600", "--domain",
                     test_domain(), "--transport", "udp-loopback", "--out-dir", (dir / "out").string()});
  const auto end = std::chrono::steady_clock::now() + 60s;
  while (std::chrono::steady_clock::now() < end &&
         read_file(dir / "out" / "logs" / "world.log").find("real time at") == std::string::npos) {
    std::this_thread::sleep_for(100ms);
  }
  ASSERT_EQ(live_children(), 1) << g.report();
  g.signal("convoy", SIGKILL);
  ASSERT_TRUE(g.wait_all(10s)) << g.report();
  const auto killed = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() < killed + 10s && live_children() != 0) std::this_thread::sleep_for(100ms);
  const bool left = live_children() != 0;
  std::printf("children gone %.1f s after the launcher's SIGKILL\n",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - killed).count());
  if (left) {  // leave none behind, whatever the outcome
    std::system(("pkill -KILL -f -- 'twr-[a-z]+ .*--domain " + test_domain() + "( |$)'").c_str());
  }
  EXPECT_FALSE(left) << "children of the SIGKILLed launcher still run";
}

TEST_F(Launcher, BadYamlNamesFileLineAndColumn) {
  const auto dir = test_dir("launch_bad");
  const auto yaml = write(dir, "world:\n  mode: lockstep\n  rat_hz: 100\n");
  ProcessGroup g(dir / "proc");
  g.start("convoy", {TWR_CONVOY_BIN, "run", yaml.string(), "--domain", test_domain()});
  ASSERT_TRUE(g.wait_all(30s));
  EXPECT_EQ(g.exit_code("convoy"), 2);  // a configuration error: nothing started
  EXPECT_NE(g.log("convoy").find(yaml.string() + ":3:3: unknown key 'rat_hz'"), std::string::npos)
      << g.log("convoy");
}

TEST_F(Launcher, RefusesABusyDomainUnlessForced) {
  const auto dir = test_dir("launch_busy");
  ProcessGroup g(dir / "proc");
  g.start("other", {TWR_MONITOR_BIN, "--headless", "--duration", "20", "--domain", test_domain()});
  {  // Once the monitor's participant is discovered (this probe leaves before the launch).
    comm::Participant probe(std::stoi(test_domain()), "twr-test-probe");
    const auto end = std::chrono::steady_clock::now() + 30s;
    const auto monitor_seen = [&] {
      for (const auto& p : probe.peers()) {
        if (p.name == "twr-monitor") return true;
      }
      return false;
    };
    while (!monitor_seen() && std::chrono::steady_clock::now() < end) {
      probe.wait_for_peers(probe.peers().size() + 1, 100ms);
    }
    ASSERT_TRUE(monitor_seen()) << g.report();
  }
  g.start("convoy", {TWR_CONVOY_BIN, "run", "--followers", "1", "--domain", test_domain(),
                     "--out-dir", (dir / "out").string()});
  ASSERT_TRUE(g.wait_for("convoy", 30s)) << g.report();
  EXPECT_EQ(g.exit_code("convoy"), 1);
  EXPECT_NE(g.log("convoy").find("is in use by 1 participant(s): twr-monitor"), std::string::npos)
      << g.log("convoy");
  g.signal("other", SIGTERM);
  ASSERT_TRUE(g.wait_all(30s));
}

// TWR_DOMAIN picks the convoy's domain as it does for the other programs (no --domain
// given); a domain above 101 is warned about (its ports reach the ephemeral range).
TEST_F(Launcher, TwrDomainPicksTheDomainAndAHighOneIsWarnedAbout) {
  const auto dir = test_dir("launch_twr_domain");
  ASSERT_GT(std::stoi(test_domain()), 101);
  ASSERT_EQ(::setenv("TWR_DOMAIN", test_domain().c_str(), 1), 0);
  ProcessGroup g(dir / "proc");
  g.start("convoy", {TWR_CONVOY_BIN, "run", "--lockstep", "--followers", "1", "--duration", "0.5",
                     "--out-dir", (dir / "out").string()});
  ::unsetenv("TWR_DOMAIN");
  ASSERT_TRUE(g.wait_all(90s)) << g.report();
  ASSERT_EQ(g.exit_code("convoy"), 0) << g.report();
  const std::string out = g.log("convoy");
  EXPECT_NE(out.find("processes on domain " + test_domain() + " "), std::string::npos) << out;
  const std::string port = std::to_string(7400 + 250 * std::stoi(test_domain()));
  EXPECT_NE(out.find("warning: domain " + test_domain() + " uses UDP ports from " + port),
            std::string::npos)
      << out;
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "summary.json"));
  EXPECT_EQ(live_children(), 0);
}

// A second run into the directory of an earlier one is refused (exit 2, the directory
// named, nothing touched); --force overwrites it.
TEST_F(Launcher, AnEarlierRunIsNotOverwrittenUnlessForced) {
  const auto dir = test_dir("launch_no_overwrite");
  const std::string out_dir = (dir / "out").string();
  const std::vector<std::string> argv{
      TWR_CONVOY_BIN, "run",      "--lockstep",  "--followers", "1",    "--duration",
      "0.5",          "--domain", test_domain(), "--out-dir",   out_dir};
  ProcessGroup g(dir / "proc");
  g.start("first", argv);
  ASSERT_TRUE(g.wait_for("first", 90s)) << g.report();
  ASSERT_EQ(g.exit_code("first"), 0) << g.report();
  const std::string summary = read_file(dir / "out" / "summary.json");
  const std::string world = read_file(dir / "out" / "world.csv");
  const std::string mcap = read_file(dir / "out" / "recording.mcap");
  ASSERT_FALSE(summary.empty());
  ASSERT_FALSE(mcap.empty());

  g.start("again", argv);
  ASSERT_TRUE(g.wait_for("again", 30s)) << g.report();
  EXPECT_EQ(g.exit_code("again"), 2) << g.report();
  EXPECT_NE(g.log("again").find("output directory '" + out_dir +
                                "' holds an earlier run (world.csv, monitor.json, summary.json, "),
            std::string::npos)
      << g.log("again");
  // The monitor's recording is a file of the run too: not deleted without --force.
  EXPECT_NE(g.log("again").find("recording.mcap, logs); choose another --out-dir"), std::string::npos)
      << g.log("again");
  EXPECT_EQ(read_file(dir / "out" / "summary.json"), summary);
  EXPECT_EQ(read_file(dir / "out" / "world.csv"), world);
  EXPECT_EQ(read_file(dir / "out" / "recording.mcap"), mcap);

  std::vector<std::string> forced = argv;
  forced.push_back("--force");
  g.start("forced", forced);
  ASSERT_TRUE(g.wait_for("forced", 90s)) << g.report();
  EXPECT_EQ(g.exit_code("forced"), 0) << g.report();
  EXPECT_FALSE(read_file(dir / "out" / "summary.json").empty());
  EXPECT_EQ(live_children(), 0);
}

// `twr-convoy test` on a passing file: exit 0, the table, and JUnit XML that xmllint
// validates against the JUnit schema (tests/launch/junit.xsd).
TEST_F(Launcher, TestOfAPassingFileExitsZeroAndWritesValidJunit) {
  const auto dir = test_dir("launch_test_pass");
  const auto yaml = write(dir, R"(world: {mode: lockstep, duration_s: 8}
leader: {profile: circle, radius: 3, speed: 1}
followers: {count: 2, controller: 2c, gap_s: 1, d0: 0.5}
expect:
  converged_within_s: 7
  max_error_m: 0.05
  closest_approach_m: {min: 0.3, during: true}
  dropped_samples: 0
  no_child_failed: true
)");
  const auto junit = dir / "results.xml";
  ProcessGroup g(dir / "proc");
  g.start("convoy", {TWR_CONVOY_BIN, "test", yaml.string(), "--domain", test_domain(), "--out-dir",
                     (dir / "out").string(), "--junit", junit.string(), "--expect", "state_hop_p99_us<=1e6"});
  ASSERT_TRUE(g.wait_all(180s)) << g.report();
  const std::string out = g.log("convoy");
  ASSERT_EQ(g.exit_code("convoy"), 0) << g.report();
  EXPECT_NE(out.find("expectation "), std::string::npos) << out;
  EXPECT_NE(out.find("14 of 14 expectations hold"), std::string::npos) << out;
  const std::string xml = read_file(junit);
  EXPECT_NE(xml.find("tests=\"14\" failures=\"0\""), std::string::npos) << xml;
  const std::string cmd = "xmllint --noout --schema '" + std::string(TWR_JUNIT_XSD) + "' '" + junit.string() + "'";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << xml;
  EXPECT_EQ(live_children(), 0);
}

// An expectation that does not hold: exit 3 (not 1: the run itself went fine), the table
// and the JUnit failure name the check, the robot and the figure.
TEST_F(Launcher, ABrokenExpectationExitsThreeNamingCheckRobotAndValue) {
  const auto dir = test_dir("launch_test_fail");
  const auto junit = dir / "results.xml";
  ProcessGroup g(dir / "proc");
  g.start("convoy", {TWR_CONVOY_BIN, "run", "--check", "--lockstep", "--followers", "1", "--duration", "2",
                     "--domain", test_domain(), "--out-dir", (dir / "out").string(), "--junit", junit.string(),
                     "--expect", "closest_approach_m[1]>=5", "--expect", "no_child_failed=true"});
  ASSERT_TRUE(g.wait_all(120s)) << g.report();
  const std::string out = g.log("convoy");
  EXPECT_EQ(g.exit_code("convoy"), 3) << g.report();
  EXPECT_NE(out.find("closest_approach_m >= 5"), std::string::npos) << out;
  EXPECT_NE(out.find("FAIL"), std::string::npos) << out;
  EXPECT_NE(out.find("robot 1: closest_approach_m 0.5"), std::string::npos) << out;
  EXPECT_NE(out.find("1 of 2 expectations hold, 1 failed"), std::string::npos) << out;
  const std::string xml = read_file(junit);
  EXPECT_NE(xml.find("name=\"closest_approach_m &gt;= 5 [robot 1]\""), std::string::npos) << xml;
  EXPECT_NE(xml.find("<failure message=\"robot 1: closest_approach_m 0.5"), std::string::npos) << xml;
  EXPECT_EQ(live_children(), 0);
}

// A during-run gate: the launcher follows the world's recording and stops a 600 s run at
// the first step where the gate fails, naming the sim time and the robots.
TEST_F(Launcher, ADuringRunGateStopsTheRunEarly) {
  const auto dir = test_dir("launch_test_gate");
  ProcessGroup g(dir / "proc");
  // Follower 1 closes from 0.5 m to 0.3 m behind the leader's path (no time gap).
  g.start("convoy", {TWR_CONVOY_BIN, "test", "--lockstep", "--followers", "1", "--gap-s", "0", "--d0", "0.3",
                     "--duration", "600", "--domain", test_domain(), "--out-dir", (dir / "out").string(),
                     "--expect", "closest_approach_m>=0.45@during"});
  ASSERT_TRUE(g.wait_all(120s)) << g.report();
  const std::string out = g.log("convoy");
  EXPECT_EQ(g.exit_code("convoy"), 3) << g.report();
  const std::string said = "closest_approach_m >= 0.45 (during) failed during the run: robot ";
  const auto at = out.find(said);
  ASSERT_NE(at, std::string::npos) << out;
  EXPECT_NE(out.find("at sim time ", at), std::string::npos) << out;
  EXPECT_NE(out.find("; stopping the run", at), std::string::npos) << out;
  const nlohmann::json j = nlohmann::json::parse(read_file(dir / "out" / "summary.json"));
  EXPECT_LT(j["sim_time_s"].get<double>(), 60.0) << "the run was not stopped early";
  EXPECT_LT(j["min_distance_m"].get<double>(), 0.45);
  EXPECT_EQ(live_children(), 0);
}

// The summary's errors are to the true reference: a follower frozen for 2 s of sim time
// (SIGSTOP, then SIGCONT) falls behind while the world brakes it, and an expectation on
// its max error after convergence fails with the figure (the command-carried error the
// summary used to report stayed below 5 cm). Synchronised on the world's recording. Over
// UDP (kUdp): a process stopped while it holds a shared-memory mutex makes Fast DDS 2.9
// abort the process waiting for it (the monitor did, once in CI).
TEST_F(Launcher, AFrozenFollowerFailsItsMaxErrorExpectation) {
  const auto dir = test_dir("launch_test_frozen");
  const auto csv = dir / "out" / "world.csv";
  ProcessGroup g(dir / "proc");
  g.start("convoy", {TWR_CONVOY_BIN, "test", "--followers", "1", "--rate", "100", "--duration",
                     "10", "--profile", "circle", "--domain", test_domain(), "--out-dir",
                     (dir / "out").string(), "--expect", "max_error_m<=0.3", kUdp[0], kUdp[1]});
  const std::string follower = "'twr-follower --id 1 .*--domain " + test_domain() + "( |$)'";
  ASSERT_TRUE(wait_for_recorded_time(csv, 6.0, 90s)) << g.report();
  ASSERT_EQ(std::system(("pkill -STOP -f -- " + follower).c_str()), 0) << g.report();
  const bool advanced = wait_for_recorded_time(csv, recorded_sim_time(csv) + 2.0, 90s);
  ASSERT_EQ(std::system(("pkill -CONT -f -- " + follower).c_str()), 0) << g.report();
  ASSERT_TRUE(advanced) << g.report();
  ASSERT_TRUE(g.wait_all(120s)) << g.report();
  const std::string out = g.log("convoy");
  EXPECT_EQ(g.exit_code("convoy"), 3) << out;
  EXPECT_NE(out.find("robot 1: max_error_m "), std::string::npos) << out;
  const nlohmann::json j = nlohmann::json::parse(read_file(dir / "out" / "summary.json"));
  const auto& f = j["robots"][1];
  SCOPED_TRACE(f.dump());
  ASSERT_TRUE(f["max_error_after_m"].is_number());
  EXPECT_GT(f["max_error_after_m"].get<double>(), 0.3);
  ASSERT_GE(f["braked"].size(), 1u);  // the world braked the silent follower
  EXPECT_GT(f["braked_s"].get<double>(), 1.0);
  EXPECT_EQ(live_children(), 0);
}

}  // namespace
}  // namespace twr::test
