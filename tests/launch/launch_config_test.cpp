// The launch file reader: the examples, every key, the messages for bad files.
#include "launch/launch_config.hpp"
#include "tests/launch/temp_file.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

namespace twr::launch {
namespace {

using ::testing::Eq;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

namespace fs = std::filesystem;

// --- The examples in launch/ ---------------------------------------------------------

std::vector<fs::path> example_files() {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(TWR_LAUNCH_DIR)) {
    if (e.path().extension() == ".yaml") out.push_back(e.path());
  }
  return out;
}

TEST(LaunchExamples, EveryExampleParsesAndValidates) {
  const auto files = example_files();
  EXPECT_GE(files.size(), 4u);  // paper, figure8, chain20, stop_and_go at least
  for (const fs::path& f : files) {
    SCOPED_TRACE(f.string());
    LaunchConfig c;
    ASSERT_NO_THROW(c = read_launch_file(f.string()));
    EXPECT_NO_THROW(validate(c));
    EXPECT_EQ(c.source, f.string());
  }
}

TEST(LaunchExamples, EachShowsWhatItsHeaderSays) {
  const std::string dir = TWR_LAUNCH_DIR;
  {
    SCOPED_TRACE("paper.yaml: section IV, one follower on B itself, lockstep, 2 pi s");
    const LaunchConfig c = read_launch_file(dir + "/paper.yaml");
    EXPECT_EQ(c.scenario, "paper");
    EXPECT_EQ(c.profile, "paper");
    EXPECT_TRUE(c.lockstep);
    EXPECT_NEAR(c.dt, 0.001, 0.0);
    EXPECT_NEAR(c.duration_s, 6.283, 0.0);
    ASSERT_EQ(followers_of(c).size(), 1u);
    EXPECT_NEAR(c.gap_s, 0.0, 0.0);
    EXPECT_NEAR(c.d0, 0.0, 0.0);
  }
  {
    SCOPED_TRACE("figure8.yaml: leader + 4 followers, real time");
    const LaunchConfig c = read_launch_file(dir + "/figure8.yaml");
    EXPECT_EQ(c.profile, "figure8");
    EXPECT_FALSE(c.lockstep);
    EXPECT_EQ(followers_of(c).size(), 4u);
  }
  {
    SCOPED_TRACE("chain20.yaml: leader + 19 followers, circle of radius 8, lockstep");
    const LaunchConfig c = read_launch_file(dir + "/chain20.yaml");
    EXPECT_EQ(c.profile, "circle");
    EXPECT_NEAR(c.radius, 8.0, 0.0);
    EXPECT_TRUE(c.lockstep);
    EXPECT_EQ(followers_of(c).size(), 19u);
  }
  {
    SCOPED_TRACE("stop_and_go.yaml: leader + 4 followers, one of them on 3c, real time");
    const LaunchConfig c = read_launch_file(dir + "/stop_and_go.yaml");
    EXPECT_EQ(c.profile, "stop-and-go");
    EXPECT_FALSE(c.lockstep);
    const auto f = followers_of(c);
    ASSERT_EQ(f.size(), 4u);
    int gas = 0;
    for (const FollowerSpec& s : f) gas += s.controller.value_or(c.controller) == "3c" ? 1 : 0;
    EXPECT_EQ(gas, 1);
  }
}

// --- Reading -------------------------------------------------------------------------

TEST(LaunchFile, FullFileFillsEveryField) {
  // The points file the launch file names, by its name alone (relative to the launch file).
  const fs::path points = write_temp("points.yaml", "points: [[1, 0], [1, 2]]\n");
  const std::string path = write_temp("full.yaml", R"(
domain: 42
transport: udp:eth0
world:
  mode: lockstep
  rate_hz: 100
  dt: 0.002
  duration_s: 12.5
  scenario: line
  line_spacing_m: 0.75
  args: ["--cmd-timeout", "0.3"]
  restart: on-failure
leader:
  profile: waypoints
  speed: 0.8
  radius: -2.5
  waypoints: )" + points.filename().string() + R"(
  args: [--start-accel, "0.2"]
  restart: on-failure
followers:
  count: 2
  controller: 1b
  gap_s: 0.7
  d0: 0.4
  list:
    - {id: 1, target: 0, controller: 3c, gap_s: 0.8, d0: 0.6, rate_hz: 50, args: [--executor, thread], restart: on-failure}
    - {id: 2}
monitor:
  dashboard: true
output:
  dir: out/full
  summary: out/full/s.json
grace_s: 1.5
force: true
)");
  const LaunchConfig c = read_launch_file(path);
  EXPECT_EQ(c.source, path);
  EXPECT_EQ(c.domain, 42);
  EXPECT_EQ(c.transport, "udp:eth0");
  EXPECT_TRUE(c.lockstep);
  EXPECT_NEAR(c.rate_hz, 100.0, 0.0);
  EXPECT_NEAR(c.dt, 0.002, 0.0);
  EXPECT_NEAR(c.duration_s, 12.5, 0.0);
  EXPECT_EQ(c.scenario, "line");
  EXPECT_NEAR(c.line_spacing_m, 0.75, 0.0);
  EXPECT_EQ(c.world_args, (std::vector<std::string>{"--cmd-timeout", "0.3"}));
  EXPECT_EQ(c.world_restart, Restart::kOnFailure);
  EXPECT_EQ(c.profile, "waypoints");
  EXPECT_NEAR(c.speed, 0.8, 0.0);
  EXPECT_NEAR(c.radius, -2.5, 0.0);
  // Relative to the launch file's directory, which is the points file's too.
  EXPECT_EQ(fs::path(c.waypoints_file), points.lexically_normal());
  EXPECT_EQ(c.leader_args, (std::vector<std::string>{"--start-accel", "0.2"}));
  EXPECT_EQ(c.leader_restart, Restart::kOnFailure);
  EXPECT_EQ(c.followers, 2);
  EXPECT_EQ(c.controller, "1b");
  EXPECT_NEAR(c.gap_s, 0.7, 0.0);
  EXPECT_NEAR(c.d0, 0.4, 0.0);
  ASSERT_EQ(c.follower_specs.size(), 2u);
  const FollowerSpec& a = c.follower_specs[0];
  EXPECT_EQ(a.id, 1);
  EXPECT_EQ(a.target, 0);
  EXPECT_EQ(a.controller, "3c");
  ASSERT_TRUE(a.gap_s && a.d0 && a.rate_hz);
  EXPECT_NEAR(*a.gap_s, 0.8, 0.0);
  EXPECT_NEAR(*a.d0, 0.6, 0.0);
  EXPECT_NEAR(*a.rate_hz, 50.0, 0.0);
  EXPECT_EQ(a.extra_args, (std::vector<std::string>{"--executor", "thread"}));
  EXPECT_EQ(a.restart, Restart::kOnFailure);
  const FollowerSpec& b = c.follower_specs[1];  // everything left to the convoy's defaults
  EXPECT_EQ(b.id, 2);
  EXPECT_FALSE(b.target || b.controller || b.gap_s || b.d0 || b.rate_hz);
  EXPECT_TRUE(b.extra_args.empty());
  EXPECT_EQ(b.restart, Restart::kNever);
  EXPECT_TRUE(c.dashboard);
  EXPECT_EQ(c.out_dir, "out/full");
  EXPECT_EQ(c.summary_path, "out/full/s.json");
  EXPECT_NEAR(c.grace_s, 1.5, 0.0);
  EXPECT_TRUE(c.force);
  EXPECT_NO_THROW(validate(c));
}

TEST(LaunchFile, ImpairmentForEveryFollowerAndOneByOne) {
  const LaunchConfig c = read_launch_file(write_temp("impair.yaml", R"(transport: lossy-udp:20
followers:
  impairment: {delay_s: 0.05, jitter_s: 0.01, loss_pct: 10, seed: 7}
  list:
    - {id: 1}
    - {id: 2, impairment: {compensate: true}}
)"));
  EXPECT_EQ(c.transport, "lossy-udp:20");
  EXPECT_NEAR(c.impairment.delay_s, 0.05, 0.0);
  EXPECT_NEAR(c.impairment.loss_pct, 10.0, 0.0);
  EXPECT_EQ(c.impairment.seed, 7);
  ASSERT_EQ(c.follower_specs.size(), 2u);
  EXPECT_FALSE(c.follower_specs[0].impairment);
  ASSERT_TRUE(c.follower_specs[1].impairment);
  EXPECT_TRUE(c.follower_specs[1].impairment->compensate);
  EXPECT_NEAR(c.follower_specs[1].impairment->jitter_s, 0.01, 0.0);  // the rest from followers.impairment
  EXPECT_NO_THROW(validate(c));
}

TEST(LaunchFile, KeepsBaseValuesWhereTheFileIsSilent) {
  // Given a base as the flags would set it
  LaunchConfig base;
  base.domain = 7;
  base.transport = "shm";
  base.lockstep = true;
  base.dt = 0.005;
  base.duration_s = 9.0;
  base.profile = "figure8";
  base.world_args = {"--seed", "3"};
  base.followers = 5;
  base.controller = "3a";
  base.d0 = 0.9;
  base.dashboard = true;
  base.out_dir = "out/base";
  base.grace_s = 4.0;
  // When the file sets only the rate, the gap and the count
  const std::string path = write_temp("partial.yaml", "world: {rate_hz: 50}\nfollowers: {gap_s: 0.3, count: 2}\n");
  const LaunchConfig c = read_launch_file(path, base);
  // Then those change and everything else is the base's
  EXPECT_NEAR(c.rate_hz, 50.0, 0.0);
  EXPECT_NEAR(c.gap_s, 0.3, 0.0);
  EXPECT_EQ(c.followers, 2);
  EXPECT_EQ(c.source, path);
  EXPECT_EQ(c.domain, 7);
  EXPECT_EQ(c.transport, "shm");
  EXPECT_TRUE(c.lockstep);
  EXPECT_NEAR(c.dt, 0.005, 0.0);
  EXPECT_NEAR(c.duration_s, 9.0, 0.0);
  EXPECT_EQ(c.profile, "figure8");
  EXPECT_EQ(c.world_args, (std::vector<std::string>{"--seed", "3"}));
  EXPECT_EQ(c.controller, "3a");
  EXPECT_NEAR(c.d0, 0.9, 0.0);
  EXPECT_TRUE(c.dashboard);
  EXPECT_EQ(c.out_dir, "out/base");
  EXPECT_NEAR(c.grace_s, 4.0, 0.0);
}

TEST(LaunchFile, EmptyFileAndEmptySectionsChangeNothing) {
  LaunchConfig base;
  base.domain = 9;
  const LaunchConfig a = read_launch_file(write_temp("empty.yaml", "# nothing\n"), base);
  EXPECT_EQ(a.domain, 9);
  const LaunchConfig b = read_launch_file(write_temp("sections.yaml", "world:\nleader:\nfollowers:\n"), base);
  EXPECT_EQ(b.domain, 9);
  EXPECT_EQ(b.followers, 3);
}

TEST(LaunchFile, CountReplacesAnEarlierListAndListSetsTheCount) {
  LaunchConfig base;
  base.follower_specs = {FollowerSpec{}};
  const LaunchConfig a = read_launch_file(write_temp("count.yaml", "followers: {count: 4}\n"), base);
  EXPECT_TRUE(a.follower_specs.empty());
  EXPECT_EQ(followers_of(a).size(), 4u);
  const LaunchConfig b = read_launch_file(write_temp("list.yaml", "followers:\n  list: [{id: 1}, {id: 2}]\n"));
  EXPECT_EQ(b.followers, 2);
}

TEST(LaunchFile, MissingFileSaysSo) {
  EXPECT_THAT([] { read_launch_file("/nonexistent/convoy.yaml"); },
              ThrowsMessage<std::invalid_argument>(Eq("cannot open /nonexistent/convoy.yaml")));
}

TEST(LaunchFile, NamesFileLineColumnAndAllowedValues) {
  struct Case {
    const char* text;
    const char* message;  // after "FILE:"
  };
  // Columns are 1-based; each comment counts to the offending node.
  const Case cases[] = {
      // line 4, key at column 3
      {"domain: 1\nworld:\n  mode: realtime\n  rat_hz: 200\n",
       "4:3: unknown key 'rat_hz' in world (allowed: mode, rate_hz, dt, duration_s, scenario, line_spacing_m, "
       "state_batch, args, restart, runner)"},
      {"domian: 3\n",
       "1:1: unknown key 'domian' at the top level (allowed: domain, transport, security, discovery, discovery_server, "
       "runner, world, leader, followers, monitor, output, grace_s, force, expect)"},
      // "discovery_server: " is 18 characters
      {"discovery_server: 10.0.0.1\n", "1:19: discovery_server must be A.B.C.D:PORT (got '10.0.0.1')"},
      // "  mode: " is 8 characters: the value starts at column 9
      {"world:\n  mode: fast\n", "2:9: world.mode must be one of realtime, lockstep (got 'fast')"},
      // "world: {rate_hz: " is 17 characters
      {"world: {rate_hz: -5}\n", "1:18: world.rate_hz must be a number in 1..10000 Hz, twr-sim's --rate range (got -5)"},
      {"world: {dt: .inf}\n", "1:13: world.dt must be a number > 0 (got .inf)"},
      {"world: {duration_s: 0}\n", "1:21: world.duration_s must be a number > 0 (got 0)"},
      // an empty value points at its key
      {"world:\n  rate_hz:\n  dt: 1\n", "2:3: world.rate_hz must be a number in 1..10000 Hz, twr-sim's --rate range (got nothing)"},
      {"followers:\n  count: three\n", "2:10: followers.count must be an integer in 1..250 (got 'three')"},
      {"followers:\n  count: 2.5\n", "2:10: followers.count must be an integer in 1..250 (got 2.5)"},
      {"followers:\n  count: 0\n", "2:10: followers.count must be an integer in 1..250 (got 0)"},
      {"followers: {gap_s: -1}\n", "1:20: followers.gap_s must be a number >= 0 (got -1)"},
      {"followers: {controller: 4a}\n",
       "1:25: followers.controller must be one of 1a, 1b, 1c, 2a, 2b, 2c, 3a, 3b, 3c (got '4a')"},
      {"domain: 300\n", "1:9: domain must be an integer in 0..232 (got 300)"},
      {"domain: -1\n", "1:9: domain must be an integer in 0..232 (got -1)"},
      {"transport: tcp\n", "1:12: transport must be one of loopback, shm, udp-loopback, lossy-udp:<pct>, udp:<interface> (got 'tcp')"},
      {"transport: 'udp:'\n",
       "1:12: transport must be one of loopback, shm, udp-loopback, lossy-udp:<pct>, udp:<interface> (got 'udp:')"},
      {"world: {scenario: s}\n", "1:19: world.scenario must be one of line, paper (got 's')"},
      {"followers: {impairment: {delay: 1}}\n",
       "1:26: unknown key 'delay' in followers.impairment (allowed: delay_s, jitter_s, loss_pct, seed, compensate)"},
      {"followers: {impairment: {loss_pct: 100}}\n", "1:36: followers.impairment.loss_pct must be a number >= 0 and < 100 (got 100)"},
      {"followers: {impairment: {jitter_s: -0.1}}\n",
       "1:36: followers.impairment.jitter_s must be a number >= 0 (got -0.1)"},
      {"transport: lossy-udp:0\n",
       "1:12: transport must be one of loopback, shm, udp-loopback, lossy-udp:<pct>, udp:<interface> (got 'lossy-udp:0')"},
      {"leader: {profile: square}\n",
       "1:19: leader.profile must be one of paper, circle, figure8, stop-and-go, waypoints (got 'square')"},
      {"leader: {radius: 0}\n", "1:18: leader.radius must be a nonzero number (got 0)"},
      {"leader: {restart: always}\n", "1:19: leader.restart must be one of never, on-failure (got 'always')"},
      {"leader: {waypoints: no_such_points.yaml}\n", "1:21: leader.waypoints: cannot open "},  // + the path
      {"world: {args: --x}\n", "1:15: world.args must be a list of strings (got '--x')"},
      // "world: {args: [a, " is 18 characters
      {"world: {args: [a, [b]]}\n", "1:19: world.args[1] must be a string (got a list)"},
      {"monitor: {dashboard: maybe}\n", "1:22: monitor.dashboard must be true or false (got 'maybe')"},
      {"force: 3\n", "1:8: force must be true or false (got 3)"},
      {"grace_s: 0\n", "1:10: grace_s must be a number > 0 and <= 3600 s (got 0)"},
      // A follower count past what a domain holds (the flag's bound, --followers 1..250).
      {"followers: {count: 100000}\n", "1:20: followers.count must be an integer in 1..250 (got 100000)"},
      {"output: {dir: ''}\n", "1:15: output.dir must be a non-empty string (got '')"},
      {"world: 5\n", "1:8: world must be a map of keys (got 5)"},
      {"- domain\n", "1:1: the launch file must be a map of keys (got a list)"},
      {"domain: 1\ndomain: 2\n", "2:1: duplicate key 'domain' at the top level"},
      // YAML syntax errors carry yaml-cpp's mark
      {"world:\n  mode: lockstep\n   dt: 1\n", "3:6: YAML syntax error: illegal map value"},
      {"force: true\n\tdomain: 1\n", "2:1: YAML syntax error: illegal tab when looking for indentation"},
      // Followers one by one. "    - {id: 1, " is 14 characters.
      {"followers:\n  list:\n    - {id: 1, gap: 1}\n",
       "3:15: unknown key 'gap' in followers.list[0] (allowed: id, target, controller, gap_s, d0, rate_hz, impairment, args, "
       "restart, runner)"},
      {"followers:\n  list:\n    - {target: 0}\n", "3:7: followers.list[0] needs an id"},
      {"followers:\n  list:\n    - {id: 0}\n", "3:12: followers.list[0].id must be an integer >= 1 (got 0)"},
      {"followers:\n  list:\n    - {id: 1, rate_hz: 0}\n",
       "3:24: followers.list[0].rate_hz must be a number > 0 and <= 10000 Hz, twr-follower's --rate range (got 0)"},
      {"followers:\n  list:\n    - {id: 1}\n    - {id: 1}\n",
       "4:12: followers.list[1].id 1 is already the id of followers.list[0]"},
      {"followers:\n  list:\n    - {id: 1}\n    - {id: 2, target: 7}\n",
       "4:23: followers.list[1].target must be 0 (the leader) or another follower's id (got 7; ids: 1, 2)"},
      {"followers:\n  list:\n    - {id: 1, target: 1}\n",
       "3:23: followers.list[0].target must differ from the follower's own id (got 1)"},
      {"followers:\n  list:\n    - {id: 1, target: 2}\n    - {id: 2, target: 1}\n",
       "3:23: followers.list[0].target: follower 1 never reaches the leader (1 -> 2 -> 1)"},
      {"followers:\n  list: []\n", "2:9: followers.list must be a non-empty list of followers (got a list)"},
      {"followers:\n  count: 3\n  list: [{id: 1}, {id: 2}]\n",
       "2:10: followers.count 3 disagrees with followers.list (2 followers); give one or the other"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.text);
    const std::string path = write_temp("bad.yaml", c.text);
    try {
      read_launch_file(path);
      ADD_FAILURE() << "no exception";
    } catch (const std::invalid_argument& e) {
      const std::string expected = path + ":" + c.message;
      if (std::string(c.message).ends_with("cannot open ")) {
        EXPECT_EQ(std::string(e.what()), expected + ::testing::TempDir() + "no_such_points.yaml");
      } else {
        EXPECT_EQ(std::string(e.what()), expected);
      }
    }
  }
}

// --- followers_of ----------------------------------------------------------------------

TEST(FollowersOf, CountGivesAChainWithTheDefaults) {
  LaunchConfig c;
  c.followers = 3;
  const auto f = followers_of(c);
  ASSERT_EQ(f.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(f[i].id, i + 1);
    EXPECT_FALSE(f[i].target || f[i].controller || f[i].gap_s || f[i].d0 || f[i].rate_hz);  // id - 1, convoy's
    EXPECT_EQ(f[i].restart, Restart::kNever);
  }
}

TEST(FollowersOf, ListWins) {
  LaunchConfig c;
  c.followers = 3;
  FollowerSpec s;
  s.id = 5;
  s.target = 0;
  c.follower_specs = {s};
  const auto f = followers_of(c);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0].id, 5);
  EXPECT_EQ(f[0].target, 0);
}

}  // namespace
}  // namespace twr::launch
