// Recordings (MCAP) end to end: a lockstep convoy's recording.mcap read by the MCAP
// project's own TypeScript reader and by twr-plot's; a monitor killed with SIGKILL (file
// read to its last chunk) and one stopped by SIGTERM (file whole); twr-replay of a
// lockstep run into twr-monitor; twr-replay's and twr-monitor's bad flags.

#include "plot/recording.hpp"

#include <signal.h>

#include <cmath>
#include <cstdio>
#include <condition_variable>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <thread>

#include "comm/cdr.hpp"
#include "comm/participant.hpp"
#include "comm/reader.hpp"
#include "comm/topics.hpp"
#include "convoy_fixture.hpp"
#include "launch/summary.hpp"
#include "mcap/mcap.hpp"

namespace twr::test {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

class Recording : public ConvoyTest {
 protected:
  // A lockstep convoy through the launcher: leader + `followers`, `seconds` of sim time.
  fs::path run_convoy(const fs::path& dir, const std::string& domain, int followers,
                      double seconds) {
    const auto yaml = dir / "convoy.yaml";
    std::ofstream(yaml) << "world: {mode: lockstep, duration_s: " << seconds
                        << ", scenario: line, line_spacing_m: 0.5}\n"
                           "leader: {profile: circle, radius: 3, speed: 1}\n"
                           "followers: {count: "
                        << followers << ", controller: 2c, gap_s: 1, d0: 0.5}\n";
    ProcessGroup g(dir / "proc");
    g.start("convoy", {TWR_CONVOY_BIN, "run", yaml.string(), "--domain", domain, "--out-dir",
                       (dir / "out").string()});
    EXPECT_TRUE(g.wait_all(180s)) << g.report();
    EXPECT_EQ(g.exit_code("convoy"), 0) << g.report();
    return dir / "out";
  }
};

// Runs `cmd` through the shell; its output (stdout and stderr) into `out`.
int shell(const std::string& cmd, std::string& out, const fs::path& log) {
  const int rc = std::system((cmd + " > '" + log.string() + "' 2>&1").c_str());
  out = read_file(log);
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

TEST_F(Recording, LockstepConvoyRecordingIsReadByMcapCoreAndEqualsTheWorld) {
  const auto dir = test_dir("recording_mcap_core");
  const fs::path out = run_convoy(dir, test_domain(), 2, 3);
  const fs::path mcap_path = out / "recording.mcap";
  ASSERT_TRUE(fs::exists(mcap_path));

  // This project's reader: the file is whole and has every topic of the convoy.
  const mcap::File f = mcap::read_file(mcap_path.string());
  EXPECT_TRUE(f.complete) << f.cut;
  std::set<std::string> topics;
  for (const auto& [id, c] : f.channels) topics.insert(c.topic);
  for (const char* t :
       {"twr/roster", "twr/world/status", "twr/0/state", "twr/1/state", "twr/2/state", "twr/0/cmd",
        "twr/1/cmd", "twr/2/cmd", "twr/1/status", "twr/2/status"}) {
    EXPECT_TRUE(topics.contains(t)) << t;
  }

  // twr-plot's reading of it: each row equals the world's own row at that step.
  const plot::Recording from_mcap = plot::read_recording(mcap_path.string());
  const plot::Recording from_csv = plot::read_recording((out / "world.csv").string());
  ASSERT_EQ(from_mcap.robots.size(), from_csv.robots.size());
  for (std::size_t i = 0; i < from_csv.robots.size(); ++i) {
    const auto& want = from_csv.robots[i];
    const auto& got = from_mcap.robots[i];
    EXPECT_EQ(got.id, want.id);
    EXPECT_EQ(got.target, want.target);
    // The monitor reads best-effort, keep-last 1: on a loaded machine it misses states of a
    // lockstep run (thousands of steps a second); every state it has must be the world's.
    EXPECT_GT(got.samples.size(), want.samples.size() / 2);
    std::map<double, const plot::Sample*> by_t;
    for (const auto& s : want.samples) by_t[s.t] = &s;
    std::size_t with_error = 0;
    for (const auto& s : got.samples) {
      const auto it = by_t.find(s.t);
      ASSERT_NE(it, by_t.end()) << "robot " << got.id << " t=" << s.t;
      EXPECT_EQ(s.x, it->second->x);
      EXPECT_EQ(s.y, it->second->y);
      EXPECT_EQ(s.psi, it->second->psi);
      EXPECT_EQ(s.u, it->second->u);
      EXPECT_EQ(s.r, it->second->r);
      if (!std::isnan(s.x_e)) {
        EXPECT_EQ(s.x_e, it->second->x_e);
        EXPECT_EQ(s.psi_e, it->second->psi_e);
        ++with_error;
      }
    }
    if (want.target >= 0) {
      EXPECT_GT(with_error, got.samples.size() / 2);
    }
  }
  // The launcher's summary from the recording.mcap: the same robots and targets.
  const auto summary_mcap =
      launch::summarize({mcap_path.string(), (out / "monitor.json").string()});
  const auto summary_csv =
      launch::summarize({(out / "world.csv").string(), (out / "monitor.json").string()});
  const auto jm = nlohmann::json::parse(summary_mcap.json),
             jc = nlohmann::json::parse(summary_csv.json);
  ASSERT_EQ(jm["robots"].size(), jc["robots"].size());
  for (std::size_t i = 0; i < jc["robots"].size(); ++i) {
    EXPECT_EQ(jm["robots"][i]["target"], jc["robots"][i]["target"]);
  }

  // The MCAP project's TypeScript reader (@mcap/core, from the npm registry).
  std::string text;
  if (shell("command -v node && command -v npm", text, dir / "which.log") != 0) {
    GTEST_SKIP() << skip_note("node or npm is not installed: the @mcap/core check did not run");
  }
  // scripts/install-deps installs the packages beside the script; else into the build tree.
  fs::path js = fs::path(TWR_MCAP_JS_SOURCE);
  if (!fs::exists(js / "node_modules" / "@mcap" / "core" / "package.json")) {
    js = fs::path(TWR_MCAP_JS_DIR);
    fs::create_directories(js);
    for (const char* name : {"package.json", "check_recording.mjs"}) {
      fs::copy_file(fs::path(TWR_MCAP_JS_SOURCE) / name, js / name,
                    fs::copy_options::overwrite_existing);
    }
  }
  if (!fs::exists(js / "node_modules" / "@mcap" / "core" / "package.json") &&
      shell("timeout 60 npm install --no-audit --no-fund --prefix '" + js.string() + "'", text,
            dir / "npm.log") != 0) {
    GTEST_SKIP() << skip_note(
        "@mcap/core is not installed (scripts/install-deps installs it) "
        "and npm could not reach its registry: " +
        text);
  }
  ASSERT_EQ(shell("node '" + (js / "check_recording.mjs").string() + "' '" + mcap_path.string() +
                      "' '" + (out / "world.csv").string() + "' '" + TWR_IDL_FILE + "'",
                  text, dir / "node.log"),
            0)
      << text;
  const auto report = nlohmann::json::parse(text.substr(text.rfind('{', text.find("\"topics\""))));
  EXPECT_EQ(report["topics"].size(), topics.size());
  for (const char* id : {"0", "1", "2"}) {
    EXPECT_GT(report["per_robot"][id].get<int>(), 1500) << id;  // of 3001 steps (best-effort)
  }
}

TEST_F(Recording, AMonitorKilledLeavesAFileReadToItsLastChunkAndSigtermAWholeOne) {
  const auto dir = test_dir("recording_killed");
  // UDP: a process killed with SIGKILL cannot remove its data-sharing files.
  const std::vector<std::string> dds{"--domain", test_domain(), "--transport", "udp-loopback"};
  auto with = [&](std::vector<std::string> a) {
    a.insert(a.end(), dds.begin(), dds.end());
    return a;
  };
  ProcessGroup g(dir / "proc");
  const fs::path killed = dir / "killed.mcap", stopped = dir / "stopped.mcap";
  g.start("monitor-kill", with({TWR_MONITOR_BIN, "--headless", "--duration", "120", "--mcap",
                                killed.string(), "--mcap-chunk-ms", "50"}));
  g.start("monitor-term", with({TWR_MONITOR_BIN, "--headless", "--duration", "120", "--mcap",
                                stopped.string(), "--mcap-compression", "lz4"}));
  g.start("world", with({TWR_SIM_BIN, "--lockstep", "--scenario", "line", "--followers", "1",
                         "--duration", "100", "--monitors", "2"}));
  g.start("leader", with({TWR_LEADER_BIN}));
  g.start("follower", with({TWR_FOLLOWER_BIN, "--id", "1"}));
  // Both files hold some chunks: the monitors record.
  const auto end = std::chrono::steady_clock::now() + 90s;
  auto big = [](const fs::path& p) {
    std::error_code ec;
    return fs::file_size(p, ec) > 200'000 && !ec;
  };
  while (std::chrono::steady_clock::now() < end && !(big(killed) && big(stopped))) {
    std::this_thread::sleep_for(50ms);
  }
  ASSERT_TRUE(big(killed) && big(stopped)) << g.report();
  g.signal("monitor-kill", SIGKILL);
  g.signal("monitor-term", SIGTERM);
  ASSERT_TRUE(g.wait_for("monitor-kill", 10s)) << g.report();
  ASSERT_TRUE(g.wait_for("monitor-term", 10s)) << g.report();
  EXPECT_EQ(g.exit_code("monitor-term"), 0) << g.report();
  for (const char* name : {"world", "leader", "follower"}) g.signal(name, SIGTERM);
  ASSERT_TRUE(g.wait_all(30s)) << g.report();

  const mcap::File cut = mcap::read_file(killed.string());
  EXPECT_FALSE(cut.complete);
  EXPECT_NE(cut.cut, "");
  EXPECT_GT(cut.chunks, 2U);
  EXPECT_GT(cut.messages.size(), 1000U);
  const mcap::File whole = mcap::read_file(stopped.string());
  EXPECT_TRUE(whole.complete) << whole.cut;
  ASSERT_TRUE(whole.statistics);
  EXPECT_EQ(whole.statistics->message_count, whole.messages.size());
  EXPECT_EQ(mcap::read_summary(stopped.string()).chunk_indexes.size(), whole.chunks);

  // twr-plot reads the cut file and says what was cut.
  std::string text;
  EXPECT_EQ(shell(std::string(TWR_PLOT_BIN) + " '" + killed.string() + "' --out-dir '" +
                      (dir / "plots").string() + "'",
                  text, dir / "plot.log"),
            0)
      << text;
  EXPECT_NE(text.find("cut short"), std::string::npos) << text;
}

TEST_F(Recording, ReplayOfALockstepRunIntoTheMonitorReproducesItsFigures) {
  const auto dir = test_dir("recording_replay");
  const fs::path out = run_convoy(dir, test_domain(), 1, 2);
  const std::string replay_domain = std::to_string(std::stoi(test_domain()) + 1);
  ProcessGroup g(dir / "proc-replay");
  const fs::path json = dir / "replayed.json";
  g.start("monitor", {TWR_MONITOR_BIN, "--headless", "--until-finished", "--json", json.string(),
                      "--domain", replay_domain});
  g.start("replay", {TWR_REPLAY_BIN, (out / "recording.mcap").string(), "--domain", replay_domain,
                     "--rate", "0.25", "--wait-readers", "30"});
  ASSERT_TRUE(g.wait_all(120s)) << g.report();
  ASSERT_EQ(g.exit_code("replay"), 0) << g.report();
  ASSERT_EQ(g.exit_code("monitor"), 0) << g.report();
  const auto a = nlohmann::json::parse(read_file(out / "monitor.json"));
  const auto b = nlohmann::json::parse(read_file(json));
  EXPECT_EQ(b["world"]["seq"], a["world"]["seq"]);
  EXPECT_EQ(b["world"]["sim_time_s"], a["world"]["sim_time_s"]);
  ASSERT_EQ(b["robots"].size(), a["robots"].size());
  // A key's value, null where the report has none.
  auto at = [](const nlohmann::json& j, const char* key) {
    return j.contains(key) ? j.at(key) : nlohmann::json();
  };
  for (std::size_t i = 0; i < a["robots"].size(); ++i) {
    const auto &ra = a["robots"][i], &rb = b["robots"][i];
    SCOPED_TRACE(rb.dump());
    EXPECT_EQ(at(rb, "id"), at(ra, "id"));
    EXPECT_EQ(at(rb, "role"), at(ra, "role"));
    EXPECT_EQ(at(rb, "target"), at(ra, "target"));
    EXPECT_EQ(at(rb, "health"), at(ra, "health"));
    EXPECT_EQ(at(rb, "last_state"), at(ra, "last_state"));
    EXPECT_EQ(at(rb, "last_error"), at(ra, "last_error"));
    EXPECT_EQ(at(rb, "own_state_hop"), at(ra, "own_state_hop"));  // the follower's own status
    EXPECT_EQ(at(rb, "bad_samples"), 0);
    // What the first monitor received, played again best-effort (keep-last 1, a loaded
    // machine): most of it, never more.
    EXPECT_GT(rb["states"].get<double>(), 0.8 * ra["states"].get<double>());
    EXPECT_LE(rb["states"].get<double>(), ra["states"].get<double>());
    EXPECT_GT(rb["commands"].get<double>(), 0.8 * ra["commands"].get<double>());
    EXPECT_LE(rb["commands"].get<double>(), ra["commands"].get<double>());
    EXPECT_LE(rb["max_error_m"].get<double>(), ra["max_error_m"].get<double>() + 1e-12);
  }
}

// A recording of twr/0/state alone: each message's sequence, log and publish times [ns]
// and CDR bytes.
struct StateMessage {
  std::uint32_t seq;
  std::uint64_t log_ns, publish_ns;
  mcap::Bytes data;
};
void write_robot_states(const fs::path& file, const std::vector<StateMessage>& messages) {
  mcap::Writer w(file.string());
  const auto c = w.add_channel(w.add_schema("twr::RobotState", "omgidl", {}), "twr/0/state", "cdr");
  for (const StateMessage& m : messages) w.write(c, m.seq, m.log_ns, m.publish_ns, m.data);
  w.close();
}

TEST_F(Recording, BadFlagsOfReplayAndMonitorAreNamed) {
  const auto dir = test_dir("recording_flags");
  const fs::path file = dir / "one.mcap";
  write_robot_states(file, {{0, 1, 1, mcap::Bytes{0, 1, 0, 0}}});
  struct Case {
    std::string args, expect;
  };
  const std::string replay = TWR_REPLAY_BIN, monitor = TWR_MONITOR_BIN;
  const std::string d = " --domain " + test_domain();
  for (const Case& c : std::vector<Case>{
           {replay + " '" + (dir / "missing.mcap").string() + "'" + d, "does not exist"},
           {replay + " '" + file.string() + "' --rate 0" + d,
            "--rate must be a number in [0.01, 1000] (got '0')"},
           {replay + " '" + file.string() + "' --rate fast" + d, "(got 'fast')"},
           {replay + " '" + file.string() + "' --topics 'twr/9/*'" + d,
            "--topics: 'twr/9/*' matches no topic of the recording (twr/0/state)"},
           {replay + " '" + (dir / "convoy.yaml").string() + "'" + d, "does not exist"},
           {monitor + " --headless --duration 1 --mcap x.mcap --mcap-compression gzip" + d,
            "--mcap-compression must be none, zstd or lz4 (got 'gzip')"},
       }) {
    std::string text;
    EXPECT_EQ(shell(c.args, text, dir / "out.log"), 2) << c.args << "\n" << text;
    EXPECT_NE(text.find(c.expect), std::string::npos) << c.args << "\n" << text;
  }
  std::ofstream(dir / "not.mcap") << "t,robot\n";
  std::string text;
  EXPECT_EQ(shell(replay + " '" + (dir / "not.mcap").string() + "'" + d, text, dir / "out.log"), 1);
  EXPECT_NE(text.find("is not an MCAP file"), std::string::npos) << text;
  std::string help;
  EXPECT_EQ(shell(replay + " --help", help, dir / "help.log"), 0);
  for (const char* flag : {"--rate", "--topics", "--domain", "--wait-readers", "--keep-stamps"}) {
    EXPECT_NE(help.find(flag), std::string::npos) << flag;
  }
}

// A recording whose second message is logged 11.6 days after its first: twr-replay sleeps
// until it is due, and SIGINT ends that sleep within a second.
TEST_F(Recording, ReplayStopsOnSigintDuringALongSleep) {
  const auto dir = test_dir("recording_sigint");
  const fs::path file = dir / "late.mcap";
  const mcap::Bytes state = comm::serialize(twr::RobotState{});
  write_robot_states(file, {{0, 0, 0, state}, {1, 1'000'000'000'000'000, 0, state}});
  // A reader of the topic: twr-replay waits for it, publishes the first message at once
  // and then sleeps until the second is due; SIGINT goes once the first has arrived.
  std::mutex mutex;
  std::condition_variable arrived;
  int received = 0;
  comm::Participant watcher(std::stoi(test_domain()), "twr-test-watch", comm::Transport{});
  comm::Reader<twr::RobotState> reader(watcher, "twr/0/state", comm::kStateProfile, {},
                                       [&](const twr::RobotState&) {
                                         {
                                           std::lock_guard lock(mutex);
                                           ++received;
                                         }
                                         arrived.notify_all();
                                       });
  ProcessGroup g(dir / "proc");
  g.start("replay", {TWR_REPLAY_BIN, file.string(), "--wait-readers", "30", "--domain",
                     test_domain()});
  {
    std::unique_lock lock(mutex);
    ASSERT_TRUE(arrived.wait_for(lock, 30s, [&] { return received > 0; }))
        << "the first message never arrived\n"
        << g.report();
  }
  const auto signalled = std::chrono::steady_clock::now();
  g.signal("replay", SIGINT);
  ASSERT_TRUE(g.wait_for("replay", 3s)) << "still running 3 s after SIGINT\n" << g.report();
  std::printf("twr-replay exited %lld ms after SIGINT\n",
              static_cast<long long>(std::chrono::duration_cast<std::chrono::milliseconds>(
                                         std::chrono::steady_clock::now() - signalled)
                                         .count()));
  EXPECT_EQ(g.exit_code("replay"), 0) << g.report();
  EXPECT_NE(g.log("replay").find("published 1 messages"), std::string::npos) << g.report();
}

}  // namespace
}  // namespace twr::test
