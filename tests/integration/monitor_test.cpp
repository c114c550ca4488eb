// twr-monitor against live convoys: the headless report checked against the world's own
// recording, and the dashboard driven in tmux like a person would.

#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "convoy_fixture.hpp"

namespace twr::test {
namespace {

using namespace std::chrono_literals;

class Monitor : public ConvoyTest {};

TEST_F(Monitor, HeadlessJsonMatchesTheWorldsRecording) {
  // A lockstep convoy that waits for one monitor: the monitor sees every step, and its
  // last state and error of each robot equal the world's last recorded row exactly.
  const auto dir = test_dir("monitor_headless");
  ProcessGroup g(dir);
  g.start("monitor", with_domain({TWR_MONITOR_BIN, "--headless", "--until-finished", "--json",
                                  (dir / "report.json").string(), "--csv",
                                  (dir / "samples.csv").string()}));
  start_convoy(g, {"--lockstep", "--monitors", "1", "--scenario", "line", "--followers", "2",
                   "--duration", "3", "--record", (dir / "world.csv").string()},
               {"--profile", "circle", "--radius", "3"}, {}, 2);
  ASSERT_TRUE(g.wait_all(120s)) << g.report();
  ASSERT_EQ(g.exit_code("world"), 0) << g.report();
  ASSERT_EQ(g.exit_code("monitor"), 0) << g.report();

  const Record rec = parse_record(read_file(dir / "world.csv"));
  const nlohmann::json j = nlohmann::json::parse(read_file(dir / "report.json"));
  ASSERT_EQ(j["robots"].size(), 3u);
  EXPECT_EQ(j["lockstep"], true);
  EXPECT_EQ(j["run_state"], 2);  // RUN_FINISHED
  for (const auto& r : j["robots"]) {
    const int id = r["id"];
    SCOPED_TRACE("robot " + std::to_string(id));
    const Sample& last = rec.robots.at(id).back();
    EXPECT_EQ(r["role"], id == 0 ? "leader" : "follower");
    EXPECT_EQ(r["target"], id - 1);
    EXPECT_EQ(r["last_state"]["seq"], 3000);
    EXPECT_EQ(r["last_state"]["x"].get<double>(), last.x);  // exact: %.17g both ways
    EXPECT_EQ(r["last_state"]["y"].get<double>(), last.y);
    // Steps 0..3000, each counted at most once. Best-effort, keep-last 1, and the world
    // waits for the monitor's readers to match, not for it to read: the first samples can
    // go before the monitor's own side of the match is complete, and a busy machine
    // overwrites some before the monitor takes them (a third of them with two other
    // convoys running on the 2 cores). It must still have seen most of them.
    EXPECT_LE(r["states"].get<int>(), 3001);
    EXPECT_GE(r["states"].get<int>(), 1501);
    EXPECT_EQ(r["bad_samples"], 0);
    if (id > 0) {
      EXPECT_EQ(r["last_error"]["x_e"].get<double>(), last.x_e);
      EXPECT_EQ(r["last_error"]["psi_e"].get<double>(), last.psi_e);
      // The world waits for the monitor's state readers only: its command readers match
      // whenever discovery gets there, so early commands may be missed.
      EXPECT_LE(r["commands"].get<int>(), 3001);
      EXPECT_GT(r["commands"].get<int>(), 1000);
      // The distance to its target, from the same last states (the target's may be one
      // step older when the monitor computed it: 1 mm at 1 m/s and 1 ms).
      const Sample& ahead = rec.robots.at(id - 1).back();
      EXPECT_NEAR(r["gap_m"].get<double>(), std::hypot(ahead.x - last.x, ahead.y - last.y), 0.01);
    }
    EXPECT_EQ(r["state_hop"]["n"], r["states"]);
  }
  // The CSV holds every state and command with its receive stamp.
  const std::string csv = read_file(dir / "samples.csv");
  EXPECT_EQ(csv.rfind("kind,robot,seq,answers_seq,sim_time", 0), 0u);
  EXPECT_GE(std::count(csv.begin(), csv.end(), '\n'), 3 * 2850 + 2 * 1000);
}

TEST_F(Monitor, StoppingWhileSamplesArriveNeverCrashes) {
  // --duration ends the monitor while every reader still delivers: the readers must stop
  // before the CSV closes. Eight monitors in turn against one real-time convoy; each exits
  // 0 with its CSV and JSON complete. Over UDP (kUdp): a data-sharing reader that joins a
  // live writer can trip an assertion inside Fast DDS 2.9 (ReaderPool::init_shared_segment,
  // "next_payload_ == end()"; the seventh monitor aborted so once in CI), and this test
  // starts eight in turn.
  const auto dir = test_dir("monitor_stop");
  ProcessGroup g(dir);
  start_convoy_over_udp(
      g, {"--scenario", "line", "--followers", "2", "--rate", "200", "--duration", "120"},
      {"--profile", "circle", "--radius", "3"}, {}, 2);
  for (int i = 0; i < 8; ++i) {
    SCOPED_TRACE("monitor run " + std::to_string(i));
    const std::string name = "monitor-" + std::to_string(i);
    const auto csv = dir / (name + ".csv"), json = dir / (name + ".json");
    g.start(name, with_domain(joined({TWR_MONITOR_BIN, "--headless", "--duration", "1.5", "--csv",
                                      csv.string(), "--json", json.string()},
                                     kUdp)));
    ASSERT_TRUE(g.wait_for(name, 60s)) << g.report();
    EXPECT_EQ(g.exit_code(name), 0) << g.report();
    EXPECT_NO_THROW(nlohmann::json::parse(read_file(json))) << read_file(json);
    const std::string text = read_file(csv);
    EXPECT_TRUE(!text.empty() && text.back() == '\n');
  }
  g.signal("world", SIGINT);
  ASSERT_TRUE(g.wait_all(60s)) << g.report();
}

// A tmux server on a socket of its own (per object: a second session never meets the
// first one's server, which may still be exiting). Its destructor kills the server,
// waits until the server process has gone and removes the socket file.
struct Tmux {
  std::string socket = [] {
    static int made = 0;
    return "twr-test-" + test_domain() + "-" + std::to_string(getpid()) + "-" +
           std::to_string(++made);
  }();
  int run(const std::string& args) const {
    return std::system(("tmux -L " + socket + " " + args + " >/dev/null 2>&1").c_str());
  }
  std::string capture() const {
    const std::string file = (test_dir("monitor_tmux_capture") / "pane.txt").string();
    std::system(
        ("tmux -L " + socket + " capture-pane -p -t mon > " + file + " 2>/dev/null").c_str());
    return read_file(file);
  }
  // Polls the pane until `needle` shows (bounded).
  bool wait_for(const std::string& needle, std::chrono::seconds limit) const {
    const auto end = std::chrono::steady_clock::now() + limit;
    while (std::chrono::steady_clock::now() < end) {
      if (capture().find(needle) != std::string::npos) return true;
      std::this_thread::sleep_for(200ms);
    }
    return false;
  }
  // Starts the server with its one session "mon"; remembers the server's pid.
  int new_session(const std::string& args) {
    const int rc = run("new-session -d -s mon " + args);
    const std::string file = (test_dir("monitor_tmux_pid") / "pid.txt").string();
    std::system(
        ("tmux -L " + socket + " display-message -p '#{pid}' > " + file + " 2>/dev/null").c_str());
    server = std::atoi(read_file(file).c_str());
    std::system(
        ("tmux -L " + socket + " display-message -p '#{socket_path}' > " + file + " 2>/dev/null")
            .c_str());
    socket_path = read_file(file);
    if (!socket_path.empty() && socket_path.back() == '\n') socket_path.pop_back();
    return rc;
  }
  // True while the server process exists and is not a zombie.
  bool server_alive() const {
    if (server <= 0) return false;
    const std::string stat = read_file("/proc/" + std::to_string(server) + "/stat");
    const auto paren = stat.rfind(')');
    return paren != std::string::npos && paren + 2 < stat.size() && stat[paren + 2] != 'Z';
  }
  ~Tmux() {
    run("kill-server");
    const auto end = std::chrono::steady_clock::now() + 10s;
    while (server_alive() && std::chrono::steady_clock::now() < end) {
      std::this_thread::sleep_for(20ms);
    }
    if (!socket_path.empty()) std::filesystem::remove(socket_path);  // tmux leaves it
  }
  int server = -1;
  std::string socket_path;
};

TEST_F(Monitor, DashboardInTmuxShowsRobotsAndMapAndQuitsCleanly) {
  if (std::system("command -v tmux >/dev/null") != 0) {
    GTEST_SKIP() << skip_note("tmux is not installed (scripts/install-deps installs it)");
  }
  const auto dir = test_dir("monitor_tmux");
  ProcessGroup g(dir);
  start_convoy(g, {"--scenario", "line", "--followers", "2", "--rate", "100", "--duration", "25"},
               {"--profile", "circle", "--radius", "3"}, {}, 2);
  for (const char* term : {"xterm-256color", "vt100"}) {  // with and without colour
    SCOPED_TRACE(term);
    Tmux t;
    ASSERT_EQ(
        t.new_session(std::string("-x 100 -y 30 'env TERM=") + term + " bash --norc --noprofile'"),
        0);
    t.run("send-keys -t mon '" + std::string(TWR_MONITOR_BIN) + " --domain " + test_domain() +
          "; echo MONITOR-EXIT=$?' Enter");
    ASSERT_TRUE(t.wait_for("health", 20s)) << t.capture();
    ASSERT_TRUE(t.wait_for("real time", 20s)) << t.capture();  // the roster has arrived
    ASSERT_TRUE(t.wait_for("\n2   foll 1", 20s)) << t.capture();
    const std::string pane = t.capture();
    EXPECT_NE(pane.find("\n0   lead"), std::string::npos) << pane;   // leader row
    EXPECT_NE(pane.find("\n2   foll 1"), std::string::npos) << pane;  // follower 2 tracks 1
    EXPECT_NE(pane.find("map"), std::string::npos) << pane;
    EXPECT_NE(pane.find("alerts"), std::string::npos) << pane;
    // Shrink to 80x24 and below, then grow: it keeps drawing.
    t.run("resize-window -t mon -x 80 -y 24");
    EXPECT_TRUE(t.wait_for("health", 5s)) << t.capture();
    t.run("resize-window -t mon -x 39 -y 7");
    EXPECT_TRUE(t.wait_for("too small", 5s)) << t.capture();
    t.run("resize-window -t mon -x 120 -y 40");
    EXPECT_TRUE(t.wait_for("health", 5s)) << t.capture();
    // Detail view and help.
    t.run("send-keys -t mon Down Enter");
    EXPECT_TRUE(t.wait_for("error history", 5s)) << t.capture();
    t.run("send-keys -t mon h");
    EXPECT_TRUE(t.wait_for("twr-monitor keys", 5s)) << t.capture();
    t.run("send-keys -t mon q");
    ASSERT_TRUE(t.wait_for("MONITOR-EXIT=0", 10s)) << t.capture();
    // The terminal is back to the shell. A terminal with an alternate screen (xterm)
    // shows the shell's screen again, without the dashboard; vt100 has none to restore.
    if (std::string(term) != "vt100") {
      EXPECT_EQ(t.capture().find("twr-monitor keys"), std::string::npos) << t.capture();
    }
  }
  g.signal("world", SIGINT);
  ASSERT_TRUE(g.wait_all(30s)) << g.report();
}

}  // namespace
}  // namespace twr::test
