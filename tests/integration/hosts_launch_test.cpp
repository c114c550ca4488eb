// One launch file for a convoy across hosts: twr-convoy starts every child through a
// `runner:` ([ip, netns, exec, <namespace>]) on the namespaces of netns_rig.hpp: the world
// and the monitor on host a (the file's default runner), the leader on b, the followers
// on c, over UDP on each host's eth0 through a Fast DDS Discovery Server on a. The
// launcher itself stays outside the three. Root only (GTEST_SKIP with the reason); the
// namespaces are removed on every path (netns_rig.hpp, and the ctest fixture
// hosts.cleanup). The bad-runner cases need neither root nor DDS: nothing starts.

#include <signal.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <string>

#include "comm/profiles.hpp"
#include "convoy_fixture.hpp"
#include "netns_rig.hpp"
#include "ssh_rig.hpp"

namespace twr::test {
namespace {

using namespace std::chrono_literals;

// Not a ConvoyTest (as AcrossHosts): with UDP on eth0 no process maps shared memory.
class LaunchAcrossHosts : public ::testing::Test {
 protected:
  void SetUp() override {
    if (geteuid() != 0) {
      GTEST_SKIP() << skip_note("network namespaces need root (euid " + std::to_string(geteuid()) +
                                ")");
    }
  }

  // The launch file: world and monitor on a (the default runner), leader on b, followers
  // on c; `world` is the world section's settings.
  // `followers_runner`: the followers' runner (default: into c's namespace).
  static std::filesystem::path write_file(const std::filesystem::path& dir, const Hosts& hosts,
                                          const std::string& world,
                                          std::string followers_runner = "") {
    const auto runner = [&](const char* host) {
      return "[" + std::string(kIp) + ", netns, exec, " + hosts.ns(host) + "]";
    };
    if (followers_runner.empty()) followers_runner = runner("c");
    const auto path = dir / "hosts.yaml";
    std::ofstream(path) << "domain: " << test_domain()
                        << "\ntransport: udp:eth0\ndiscovery_server: " << Hosts::address(0)
                        << ":11811\nrunner: " << runner("a") << "\nworld: {" << world
                        << "}\nleader: {profile: circle, radius: 3, runner: " << runner("b")
                        << "}\nfollowers: {count: 2, runner: " << followers_runner << "}\n";
    return path;
  }

  // The pids twr-convoy reported for its children ("world started through ... (pid N)").
  static std::map<std::string, int> reported_pids(const std::string& log) {
    std::map<std::string, int> out;
    const std::regex line("twr-convoy: ([a-z0-9-]+) started through [^\\n]* \\(pid ([0-9]+)\\)");
    for (std::sregex_iterator it(log.begin(), log.end(), line), end; it != end; ++it) {
      out[(*it)[1].str()] = std::stoi((*it)[2].str());
    }
    return out;
  }

  // The pids of programs_in(hosts, host).
  static std::vector<pid_t> pids_in(const Hosts& hosts, const std::string& host) {
    std::vector<pid_t> out;
    for (const std::string& p : programs_in(hosts, host)) out.push_back(std::stoi(p));
    return out;
  }

  // The project's programs (argv[0] named twr-*) running in host `host`'s namespace.
  static std::vector<std::string> programs_in(const Hosts& hosts, const std::string& host) {
    std::vector<std::string> out;
    std::istringstream pids(capture(std::string(kIp) + " netns pids " + hosts.ns(host)));
    std::string pid;
    while (pids >> pid) {
      const std::string cmdline = read_file("/proc/" + pid + "/cmdline");
      const std::string argv0 = cmdline.substr(0, cmdline.find('\0'));
      const std::string name = std::filesystem::path(argv0).filename().string();
      if (name.rfind("twr-", 0) == 0) out.push_back(pid + " " + name);
    }
    return out;
  }
};

TEST_F(LaunchAcrossHosts, OneLaunchFileRunsTheConvoyOnThreeHosts) {
  Hosts hosts;
  if (!hosts.ok()) GTEST_SKIP() << skip_note("cannot create network namespaces: " + hosts.error());
  const auto dir = test_dir("hosts_launch_runner");
  ProcessGroup g(dir / "proc");
  g.start("server", hosts.on("a", {TWR_DISCOVERY_SERVER_SCRIPT, Hosts::address(0), "11811"}));
  const auto yaml = write_file(dir, hosts, "mode: lockstep, duration_s: 8, line_spacing_m: 2");
  g.start("convoy", {TWR_CONVOY_BIN, "run", yaml.string(), "--out-dir", (dir / "out").string()});
  ASSERT_TRUE(g.wait_for("convoy", 150s)) << g.report();
  ASSERT_EQ(g.exit_code("convoy"), 0) << g.report();
  const std::string out = g.log("convoy");
  // The launcher's own network is none of the children's: no domain probe there.
  EXPECT_NE(out.find("every child starts through a runner: no domain check"), std::string::npos)
      << out;
  const auto pids = reported_pids(out);
  EXPECT_EQ(pids.size(), 5u) << out;
  // Each child ran on its host: the runner in front of its command (its log's first line).
  const std::map<std::string, std::string> host_of{
      {"world", "a"}, {"monitor", "a"}, {"leader", "b"}, {"follower-1", "c"}, {"follower-2", "c"}};
  for (const auto& [name, host] : host_of) {
    const std::string log = read_file(dir / "out" / "logs" / (name + ".log"));
    EXPECT_EQ(
        log.rfind(
            "twr-convoy: command: " + std::string(kIp) + " netns exec " + hosts.ns(host) + " /", 0),
        0u)
        << name << ": " << log.substr(0, 300);
  }
  for (int i = 0; i < 3; ++i) EXPECT_GT(hosts.rx_bytes(i), 10000) << "host " << Hosts::kNames[i];
  const nlohmann::json j = nlohmann::json::parse(read_file(dir / "out" / "summary.json"));
  EXPECT_EQ(j["steps"], 8001);
  ASSERT_EQ(j["robots"].size(), 3u);
  double latest = 0;  // from 2 m apart, the chain has something to converge from
  for (const auto& r : j["robots"]) {
    if (r["target"] == -1) continue;
    SCOPED_TRACE(r.dump());
    ASSERT_FALSE(r["converged_at_s"].is_null());
    latest = std::max(latest, r["converged_at_s"].get<double>());
  }
  EXPECT_GT(latest, 0.5);
}

TEST_F(LaunchAcrossHosts, SigtermToTheLauncherStopsEveryRemoteChild) {
  Hosts hosts;
  if (!hosts.ok()) GTEST_SKIP() << skip_note("cannot create network namespaces: " + hosts.error());
  const auto dir = test_dir("hosts_launch_sigterm");
  ProcessGroup g(dir / "proc");
  g.start("server", hosts.on("a", {TWR_DISCOVERY_SERVER_SCRIPT, Hosts::address(0), "11811"}));
  const auto yaml = write_file(dir, hosts, "mode: realtime, rate_hz: 100, duration_s: 600");
  g.start("convoy", {TWR_CONVOY_BIN, "run", yaml.string(), "--out-dir", (dir / "out").string()});
  // Once the world has recorded a second of sim time, SIGTERM the launcher only.
  ASSERT_TRUE(wait_for_recorded_time(dir / "out" / "world.csv", 1.0, 60s)) << g.report();
  // Every child the launcher reported runs in its host's namespace.
  const auto pids = reported_pids(g.log("convoy"));
  ASSERT_EQ(pids.size(), 5u) << g.report();
  std::set<int> in_hosts;
  for (const char* h : Hosts::kNames) {
    std::istringstream ns_pids(capture(std::string(kIp) + " netns pids " + hosts.ns(h)));
    for (int pid = 0; ns_pids >> pid;) in_hosts.insert(pid);
  }
  for (const auto& [name, pid] : pids)
    EXPECT_TRUE(in_hosts.count(pid)) << name << " (pid " << pid << ")";
  EXPECT_EQ(programs_in(hosts, "c").size(), 2u);

  g.signal("convoy", SIGTERM);
  ASSERT_TRUE(g.wait_for("convoy", 60s)) << g.report();
  EXPECT_EQ(g.exit_code("convoy"), 128 + SIGTERM) << g.report();
  // None of the remote children is left: not by the launcher's pids, not in any host.
  for (const auto& [name, pid] : pids) {
    EXPECT_FALSE(std::filesystem::exists("/proc/" + std::to_string(pid) + "/cmdline") &&
                 read_file("/proc/" + std::to_string(pid) + "/cmdline").find("twr-") !=
                     std::string::npos)
        << name << " (pid " << pid << ") still runs";
  }
  for (const char* h : Hosts::kNames) {
    const auto left = programs_in(hosts, h);
    EXPECT_TRUE(left.empty()) << "host " << h << " still runs " << left.front();
  }
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "summary.json")) << g.report();
}

// The world and the followers through ssh: `runner: [ip, netns, exec, <a>, ssh, -tt, -F,
// CONFIG, host-c]`, so that an OpenSSH client on host a logs in to the Dropbear server of
// host c (ssh_rig.hpp), which starts each of them there (the monitor stays on a, the
// leader on b). A lockstep run converges, with the world's output copied into its log as
// plain lines; then, in real time, SIGTERM to the launcher ends its ssh clients, the
// server hangs up their terminals, and no program is left on any host.
TEST_F(LaunchAcrossHosts, ThroughSshTheFollowersRunOnTheirHostAndStopWithTheLauncher) {
  Hosts hosts;
  if (!hosts.ok()) GTEST_SKIP() << skip_note("cannot create network namespaces: " + hosts.error());
  const auto dir = test_dir("hosts_launch_ssh");
  ProcessGroup g(dir / "proc");
  const SshHost ssh(g, hosts, 2, dir);
  ASSERT_TRUE(ssh.ok()) << ssh.error();
  // The hang-up alone ends a remote program: a follower with no world to wait for (its
  // start timeout 120 s) ends once its ssh client does. It reads a copy of the QoS
  // profiles of its own at its start: that open says it runs.
  const auto profiles = dir / "lone-profiles.xml";
  std::filesystem::copy_file(comm::profiles_path(), profiles,
                             std::filesystem::copy_options::overwrite_existing);
  OpenWatch started(profiles);
  g.start("lone", hosts.on("a", {"/usr/bin/ssh", "-tt", "-F", ssh.config(), ssh.name(), "env",
                                 "TWR_QOS_PROFILES=" + profiles.string(), TWR_FOLLOWER_BIN, "--id",
                                 "9", "--domain", test_domain(), "--transport", "udp:eth0",
                                 "--start-timeout", "120"}));
  ASSERT_TRUE(started.wait(30s)) << g.report();
  const std::vector<pid_t> lone = pids_in(hosts, "c");
  ASSERT_EQ(lone.size(), 1u) << ::testing::PrintToString(programs_in(hosts, "c"));
  g.signal("lone", SIGTERM);
  ASSERT_TRUE(g.wait_for("lone", 10s)) << g.report();
  EXPECT_TRUE(wait_for_exit(lone.front(), 10s)) << "the follower outlived its ssh client";

  g.start("server", hosts.on("a", {TWR_DISCOVERY_SERVER_SCRIPT, Hosts::address(0), "11811"}));
  const std::string runner = "[" + std::string(kIp) + ", netns, exec, " + hosts.ns("a") +
                             ", ssh, -tt, -F, " + ssh.config() + ", " + ssh.name() + "]";

  const auto lockstep = dir / "lockstep";
  std::filesystem::create_directories(lockstep);
  const auto yaml =
      write_file(lockstep, hosts,
                 "mode: lockstep, duration_s: 8, line_spacing_m: 2, runner: " + runner, runner);
  g.start("convoy",
          {TWR_CONVOY_BIN, "run", yaml.string(), "--out-dir", (lockstep / "out").string()});
  ASSERT_TRUE(g.wait_for("convoy", 150s)) << g.report();
  ASSERT_EQ(g.exit_code("convoy"), 0) << g.report() << g.log("sshd");
  for (const char* name : {"world", "follower-1", "follower-2"}) {
    const std::string log = read_file(lockstep / "out" / "logs" / (std::string(name) + ".log"));
    SCOPED_TRACE(log.substr(0, 600));
    const std::string command = "twr-convoy: command: " + std::string(kIp) + " netns exec " +
                                hosts.ns("a") + " ssh -tt -F " + ssh.config() + " " + ssh.name() +
                                " /";
    EXPECT_EQ(log.rfind(command, 0), 0u);
    EXPECT_EQ(log.find('\r'), std::string::npos);  // a terminal's lines, written as plain lines
  }
  // The world's own lines came back through the terminal.
  EXPECT_NE(read_file(lockstep / "out" / "logs" / "world.log").find("\ntwr-sim: 8000 steps in "),
            std::string::npos);
  const nlohmann::json j = nlohmann::json::parse(read_file(lockstep / "out" / "summary.json"));
  EXPECT_EQ(j["steps"], 8001);
  ASSERT_EQ(j["robots"].size(), 3u);
  for (const auto& r : j["robots"]) {
    SCOPED_TRACE(r.dump());
    if (r["target"] != -1) {
      EXPECT_FALSE(r["converged_at_s"].is_null());
    }
  }
  EXPECT_TRUE(programs_in(hosts, "c").empty());

  const auto realtime = dir / "realtime";
  std::filesystem::create_directories(realtime);
  const auto rt_yaml = write_file(
      realtime, hosts, "mode: realtime, rate_hz: 100, duration_s: 600, runner: " + runner, runner);
  g.start("convoy-rt",
          {TWR_CONVOY_BIN, "run", rt_yaml.string(), "--out-dir", (realtime / "out").string()});
  ASSERT_TRUE(wait_for_recorded_time(realtime / "out" / "world.csv", 1.0, 60s)) << g.report();
  const std::vector<pid_t> remote = pids_in(hosts, "c");  // the world and the followers
  EXPECT_EQ(remote.size(), 3u) << ::testing::PrintToString(programs_in(hosts, "c"));
  g.signal("convoy-rt", SIGTERM);
  ASSERT_TRUE(g.wait_for("convoy-rt", 60s)) << g.report();
  EXPECT_EQ(g.exit_code("convoy-rt"), 128 + SIGTERM) << g.report();
  // The hang-up reaches each remote program once its ssh client is gone: none is left.
  for (const pid_t pid : remote) EXPECT_TRUE(wait_for_exit(pid, 10s)) << "pid " << pid;
  EXPECT_TRUE(programs_in(hosts, "c").empty())
      << "host c still runs " << ::testing::PrintToString(programs_in(hosts, "c"));
  for (const char* h : {"a", "b"}) EXPECT_TRUE(programs_in(hosts, h).empty()) << "host " << h;
}

// A bad runner is a configuration error (exit 2) naming the field and the value; nothing
// starts (no root needed).
TEST(LaunchRunner, ABadRunnerExitsTwoNamingTheFieldAndTheValue) {
  const auto dir = test_dir("hosts_launch_bad_runner");
  const std::vector<std::pair<std::string, std::string>> cases{
      {"followers: {count: 1, runner: []}\n",
       "followers.runner must be a non-empty list of strings"},
      {"followers: {count: 1, runner: []}\n", "(got [])"},
      {"world:\n  runner: [ssh, {host: a}]\n",
       ":2:17: world.runner[1] must be a non-empty string (got {host: a})"},
      {"runner: [twr-no-such-runner, x]\n", "runner: twr-no-such-runner not found in PATH"},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const auto& [text, message] = cases[i];
    SCOPED_TRACE(text);
    const auto yaml = dir / ("bad" + std::to_string(i) + ".yaml");
    std::ofstream(yaml) << text;
    ProcessGroup g(dir / ("proc" + std::to_string(i)));
    g.start("convoy", {TWR_CONVOY_BIN, "run", yaml.string(), "--domain", test_domain(), "--out-dir",
                       (dir / ("out" + std::to_string(i))).string()});
    ASSERT_TRUE(g.wait_all(30s)) << g.report();
    EXPECT_EQ(g.exit_code("convoy"), 2) << g.report();
    EXPECT_NE(g.log("convoy").find(message), std::string::npos) << g.log("convoy");
    EXPECT_EQ(g.log("convoy").find("(pid "), std::string::npos)
        << g.log("convoy");  // no child started
  }
}

}  // namespace
}  // namespace twr::test
