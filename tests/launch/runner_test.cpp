// `runner:` in the launch file (launch_config.cpp) and what the launcher makes of it
// (runner.cpp): which child starts through which runner, its argv, and the checks that
// do not apply to a child elsewhere. No DDS, no child process.

#include "launch/runner.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "launch/launch_config.hpp"
#include "tests/launch/temp_file.hpp"

namespace twr::launch {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
namespace fs = std::filesystem;

std::vector<std::string> command_of(const LaunchConfig& c, const std::string& child) {
  const auto r = runner_of(c, child);
  return r ? r->command : std::vector<std::string>{};
}

TEST(RunnerFile, ADefaultForEveryChildAndOverridesPerChildAndGroup) {
  const std::string path = write_temp("full.yaml", R"(runner: [ssh, -tt, robot1]
world: {runner: local}
leader: {runner: {command: [ssh, robot2], programs: /opt/twr/bin}}
followers:
  runner: [ip, netns, exec, ns3]
  list:
    - {id: 1}
    - {id: 2, runner: [taskset, -c, 1]}
)");
  const LaunchConfig c = read_launch_file(path);
  EXPECT_NO_THROW(validate(c));
  EXPECT_TRUE(command_of(c, "world").empty());  // local over the default
  EXPECT_THAT(command_of(c, "leader"), ElementsAre("ssh", "robot2"));
  EXPECT_EQ(runner_of(c, "leader")->programs, "/opt/twr/bin");
  EXPECT_EQ(runner_of(c, "leader")->field, "leader.runner");
  EXPECT_THAT(command_of(c, "follower-1"), ElementsAre("ip", "netns", "exec", "ns3"));
  EXPECT_EQ(runner_of(c, "follower-1")->field, "followers.runner");
  EXPECT_THAT(command_of(c, "follower-2"), ElementsAre("taskset", "-c", "1"));  // numbers are words
  EXPECT_EQ(runner_of(c, "follower-2")->field, "followers.list[1].runner");
  EXPECT_THAT(command_of(c, "monitor"), ElementsAre("ssh", "-tt", "robot1"));
  EXPECT_EQ(runner_of(c, "monitor")->field, "runner");
  EXPECT_TRUE(runner_of(c, "monitor")->programs.empty());
  EXPECT_THAT(children_through_runners(c),
              ElementsAre("leader (ssh robot2)", "follower-1 (ip netns exec ns3)",
                          "follower-2 (taskset -c 1)", "monitor (ssh -tt robot1)"));
}

TEST(RunnerFile, NoRunnerStartsEveryChildHere) {
  const LaunchConfig c = read_launch_file(write_temp("none.yaml", "followers: {count: 2}\n"));
  for (const std::string& name : child_names(c)) EXPECT_FALSE(runner_of(c, name)) << name;
  EXPECT_THAT(child_names(c),
              ElementsAre("world", "leader", "follower-1", "follower-2", "monitor"));
  EXPECT_TRUE(children_through_runners(c).empty());
}

TEST(RunnerFile, ABadRunnerNamesFileLineColumnFieldAndValue) {
  const std::vector<std::pair<std::string, std::string>> cases{
      {"runner: []\n", ":1:9: runner must be a non-empty list of strings"},
      {"runner: []\n", "(got [])"},
      {"world: {runner: [ssh, [a, b]]}\n",
       ":1:23: world.runner[1] must be a non-empty string (got [a, b])"},
      {"world: {runner: [ssh, {host: a}]}\n",
       ":1:23: world.runner[1] must be a non-empty string (got {host: a})"},
      {"leader: {runner: [ssh, ~]}\n", "leader.runner[1] must be a non-empty string (got nothing)"},
      {"followers: {list: [{id: 1, runner: ['']}]}\n",
       "followers.list[0].runner[0] must be a non-empty string (got '')"},
      {"runner: ssh robot3\n", ":1:9: runner must be a non-empty list of strings"},
      {"runner: ssh robot3\n", "(got 'ssh robot3')"},
      {"runner: 3\n", "(got 3)"},
      {"monitor: {runner: {programs: /opt}}\n", ":1:19: monitor.runner needs a command"},
      {"runner: {command: [], programs: /opt}\n",
       "runner.command must be a non-empty list of strings"},
      {"runner: {command: [ssh, a], programs: bin}\n",
       ":1:39: runner.programs must be an absolute directory on the other side, or PATH (got "
       "'bin')"},
      {"runner: {command: [ssh], host: a}\n",
       ":1:26: unknown key 'host' in runner (allowed: command, programs)"},
      {"monitor: {runnr: [ssh, a]}\n",
       "unknown key 'runnr' in monitor (allowed: dashboard, runner)"},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const auto& [text, message] = cases[i];
    SCOPED_TRACE(text);
    const std::string path = write_temp("bad" + std::to_string(i) + ".yaml", text);
    try {
      read_launch_file(path);
      ADD_FAILURE() << "accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_THAT(e.what(), HasSubstr(message));
      EXPECT_THAT(e.what(), HasSubstr(path));
    }
  }
}

class RunThrough : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) / "runner_bin";
    fs::create_directories(dir_);
    std::ofstream(dir_ / "fake-runner") << "#!/bin/sh\nexec \"$@\"\n";
    fs::permissions(dir_ / "fake-runner", fs::perms::owner_all);
  }
  static ChildSpec world() {
    return {"world", {"/build/sim_world/twr-sim", "--rate", "100"}, Restart::kNever, false};
  }
  fs::path dir_;
};

TEST_F(RunThrough, TheRunnerGoesInFrontFoundInPath) {
  ChildSpec c = world();
  run_through(c, {{"fake-runner", "a"}, "", "world.runner"}, "twr-sim",
              "/nonexistent:" + dir_.string());
  EXPECT_THAT(c.argv, ElementsAre((dir_ / "fake-runner").string(), "a", "/build/sim_world/twr-sim",
                                  "--rate", "100"));
}

TEST_F(RunThrough, ProgramsGivesTheDirectoryOnTheOtherSideOrItsPath) {
  ChildSpec in_dir = world();
  run_through(in_dir, {{(dir_ / "fake-runner").string()}, "/opt/twr/bin", "runner"}, "twr-sim", "");
  EXPECT_THAT(in_dir.argv, ElementsAre((dir_ / "fake-runner").string(), "/opt/twr/bin/twr-sim",
                                       "--rate", "100"));
  ChildSpec by_path = world();
  run_through(by_path, {{(dir_ / "fake-runner").string()}, "PATH", "runner"}, "twr-sim", "");
  EXPECT_THAT(by_path.argv,
              ElementsAre((dir_ / "fake-runner").string(), "twr-sim", "--rate", "100"));
}

TEST_F(RunThrough, ARunnerFoundNowhereNamesItsField) {
  ChildSpec c = world();
  EXPECT_THROW(
      {
        try {
          run_through(c, {{"twr-no-such-runner"}, "", "followers.list[2].runner"}, "twr-follower",
                      dir_.string());
        } catch (const std::invalid_argument& e) {
          EXPECT_THAT(e.what(),
                      HasSubstr("followers.list[2].runner: twr-no-such-runner not found in PATH"));
          throw;
        }
      },
      std::invalid_argument);
  EXPECT_THROW(
      {
        try {
          run_through(c, {{"/nonexistent/ssh"}, "", "runner"}, "twr-follower", dir_.string());
        } catch (const std::invalid_argument& e) {
          EXPECT_THAT(e.what(), HasSubstr("runner: cannot run /nonexistent/ssh"));
          throw;
        }
      },
      std::invalid_argument);
  EXPECT_THAT(c.argv, ElementsAre("/build/sim_world/twr-sim", "--rate", "100"));  // unchanged
}

TEST(RunnerChecks, TheLaunchersOwnServerIsRefusedForAChildElsewhere) {
  LaunchConfig c;
  c.followers = 50;  // auto: a server of the launcher's own
  EXPECT_NO_THROW(check_runner_discovery(c, plan_discovery(c, 0)));  // all here
  c.leader_runner = Runner{{"ssh", "robot2"}, "", "leader.runner"};
  try {
    check_runner_discovery(c, plan_discovery(c, 0));
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("listens on 127.0.0.1 of the launcher's host"));
    EXPECT_THAT(e.what(), HasSubstr("leader (ssh robot2)"));
    EXPECT_THAT(e.what(), HasSubstr("give discovery_server: IP:PORT"));
  }
  c.discovery_server = "10.0.0.1:11811";  // the user's server: reached from every host
  EXPECT_NO_THROW(check_runner_discovery(c, plan_discovery(c, 0)));
  c.discovery_server.clear();
  c.discovery = "simple";
  EXPECT_NO_THROW(check_runner_discovery(c, plan_discovery(c, 0)));
}

TEST(RunnerChecks, AOneHostTransportWithRunnersIsWarnedAboutNotRefused) {
  LaunchConfig c;
  EXPECT_EQ(runner_transport_warning(c), "");  // no runner
  c.runner = Runner{{"ip", "netns", "exec", "b"}, "", "runner"};
  for (const char* t : {"loopback", "shm", "udp-loopback", "lossy-udp:5"}) {
    c.transport = t;
    EXPECT_THAT(runner_transport_warning(c),
                HasSubstr("transport " + std::string(t) + " stays on each host"));
  }
  c.transport = "udp:eth0";
  EXPECT_EQ(runner_transport_warning(c), "");
  c.transport = "loopback";
  c.runner = Runner{{}, "", "runner"};  // runner: local
  EXPECT_EQ(runner_transport_warning(c), "");
}

}  // namespace
}  // namespace twr::launch
