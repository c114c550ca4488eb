// The launch configuration's rules: validate(), security and its grants, the domain
// warning and an earlier run in the output directory.
#include "launch/grants.hpp"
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

// --- validate --------------------------------------------------------------------------

FollowerSpec spec(int id, std::optional<int> target = std::nullopt, std::vector<std::string> args = {}) {
  FollowerSpec s;
  s.id = id;
  s.target = target;
  s.extra_args = std::move(args);
  return s;
}

TEST(Validate, DefaultsAndThePaperChainPass) {
  EXPECT_NO_THROW(validate(LaunchConfig{}));
  LaunchConfig paper;
  paper.scenario = "paper";
  paper.profile = "paper";
  paper.followers = 3;
  EXPECT_NO_THROW(validate(paper));
  paper.follower_specs = {spec(1, 0), spec(2), spec(3, 2)};
  EXPECT_NO_THROW(validate(paper));
  LaunchConfig branches;  // a line start allows any tree rooted at the leader
  branches.follower_specs = {spec(1, 0), spec(2, 0), spec(7, 1)};
  EXPECT_NO_THROW(validate(branches));
}

TEST(Validate, NamesTheFieldAndTheValue) {
  struct Case {
    const char* message;  // after "flags: "
    std::function<void(LaunchConfig&)> change;
  };
  const Case cases[] = {
      {"domain must be in 0..232 (got 233)", [](LaunchConfig& c) { c.domain = 233; }},
      {"transport must be one of loopback, shm, udp-loopback, lossy-udp:<pct>, udp:<interface> (got 'tcp')",
       [](LaunchConfig& c) { c.transport = "tcp"; }},
      {"world.rate_hz must be in 1..10000 Hz, twr-sim's --rate range (got -1)", [](LaunchConfig& c) { c.rate_hz = -1; }},
      // The children's ranges: twr-sim --rate, twr-follower --rate.
      {"world.rate_hz must be in 1..10000 Hz, twr-sim's --rate range (got 20000)",
       [](LaunchConfig& c) { c.rate_hz = 20000; }},
      {"followers.list[0].rate_hz must be > 0 and <= 10000 Hz, twr-follower's --rate range (got 20000)",
       [](LaunchConfig& c) {
         c.follower_specs = {spec(1)};
         c.follower_specs[0].rate_hz = 20000;
       }},
      {"world.dt must be > 0 (got 0)", [](LaunchConfig& c) { c.dt = 0; }},
      {"world.duration_s must be > 0 (got 0)", [](LaunchConfig& c) { c.duration_s = 0; }},
      {"world.scenario must be one of line, paper (got 'ring')", [](LaunchConfig& c) { c.scenario = "ring"; }},
      {"leader.profile must be one of paper, circle, figure8, stop-and-go, waypoints (got 'box')",
       [](LaunchConfig& c) { c.profile = "box"; }},
      {"leader.speed must be > 0 (got 0)", [](LaunchConfig& c) { c.speed = 0; }},
      {"leader.radius must be nonzero for profile 'circle' (got 0)", [](LaunchConfig& c) { c.radius = 0; }},
      {"leader.profile 'waypoints' needs leader.waypoints", [](LaunchConfig& c) { c.profile = "waypoints"; }},
      {"followers.count must be in 1..250 (got 0)", [](LaunchConfig& c) { c.followers = 0; }},
      {"followers.controller must be one of 1a, 1b, 1c, 2a, 2b, 2c, 3a, 3b, 3c (got '2d')",
       [](LaunchConfig& c) { c.controller = "2d"; }},
      {"followers.gap_s must be >= 0 (got -0.5)", [](LaunchConfig& c) { c.gap_s = -0.5; }},
      {"followers.list[1].controller must be one of 1a, 1b, 1c, 2a, 2b, 2c, 3a, 3b, 3c (got 'x')",
       [](LaunchConfig& c) {
         c.follower_specs = {spec(1), spec(2)};
         c.follower_specs[1].controller = "x";
       }},
      {"followers.list[0].id must be >= 1 (got 0)", [](LaunchConfig& c) { c.follower_specs = {spec(0, 0)}; }},
      {"followers.list[1].id 1 is already the id of followers.list[0]",
       [](LaunchConfig& c) { c.follower_specs = {spec(1), spec(1, 0)}; }},
      {"followers.list[0].target must differ from the follower's own id (got 2)",
       [](LaunchConfig& c) { c.follower_specs = {spec(2, 2)}; }},
      // id 3 without a target tracks 2, which is not a follower here
      {"followers.list[1].target must be 0 (the leader) or another follower's id (got 2; ids: 1, 3)",
       [](LaunchConfig& c) { c.follower_specs = {spec(1), spec(3)}; }},
      {"followers.list[0].target: follower 1 never reaches the leader (1 -> 3 -> 2 -> 1)",
       [](LaunchConfig& c) { c.follower_specs = {spec(1, 3), spec(2, 1), spec(3, 2)}; }},
      {"world.scenario 'paper' requires leader.profile 'paper' (got 'circle'): the paper's leader drives eq. (32)",
       [](LaunchConfig& c) { c.scenario = "paper"; }},
      {"world.scenario 'paper' needs one chain: follower ids 1..2 in order, each tracking id - 1 "
       "(followers.list[1] is id 2 tracking 0)",
       [](LaunchConfig& c) {
         c.scenario = c.profile = "paper";
         c.follower_specs = {spec(1), spec(2, 0)};
       }},
      {"grace_s must be > 0 and <= 3600 s (got 0)", [](LaunchConfig& c) { c.grace_s = 0; }},
      // Numbers that would overflow a conversion or never end the run.
      {"grace_s must be > 0 and <= 3600 s (got 1e+300)", [](LaunchConfig& c) { c.grace_s = 1e300; }},
      {"world.duration_s must be at least one step of 0.01 s (got 0.001)",
       [](LaunchConfig& c) {
         c.lockstep = true;
         c.dt = 0.01;
         c.duration_s = 0.001;
       }},
      {"world.duration_s must be at least one step of 0.01 s (got 0.005)",
       [](LaunchConfig& c) {
         c.lockstep = false;
         c.rate_hz = 100;
         c.duration_s = 0.005;
       }},
      {"world.duration_s must be at most 1e+12 steps of 0.01 s (got 1e+300)",
       [](LaunchConfig& c) {
         c.lockstep = false;
         c.rate_hz = 100;
         c.duration_s = 1e300;
       }},
  };
  for (const Case& k : cases) {
    SCOPED_TRACE(k.message);
    LaunchConfig c;
    k.change(c);
    EXPECT_THAT([&] { validate(c); }, ThrowsMessage<std::invalid_argument>(Eq(std::string("flags: ") + k.message)));
  }
}

TEST(Validate, NamesTheLaunchFile) {
  const std::string path = write_temp("paper_circle.yaml", "world: {scenario: paper}\nleader: {profile: circle}\n");
  const LaunchConfig c = read_launch_file(path);
  EXPECT_THAT([&] { validate(c); },
              ThrowsMessage<std::invalid_argument>(HasSubstr(path + ": world.scenario 'paper' requires leader.profile")));
}

// --- Security: each child its own bundle, and what its followers must be granted ---

TEST(LaunchFile, SecurityIsRelativeToTheFileAndEachChildGetsItsOwnBundle) {
  const fs::path dir = fs::path(::testing::TempDir()) / "launch_security";
  fs::create_directories(dir / "pki" / "bundles");
  fs::create_directories(dir / "bundle");
  std::ofstream(dir / "bundle" / "cert.pem") << "x";
  std::ofstream(dir / "convoy.yaml") << "security: pki\ndiscovery_server: 10.0.0.1:11811\n";
  const LaunchConfig c = read_launch_file((dir / "convoy.yaml").string());
  EXPECT_EQ(c.security, (dir / "pki").lexically_normal().string());
  EXPECT_EQ(c.discovery_server, "10.0.0.1:11811");
  EXPECT_EQ(security_bundle_of(c, "follower-2"), (dir / "pki" / "bundles" / "follower-2").string());
  EXPECT_EQ(security_bundle_of(c, "monitor"), (dir / "pki" / "bundles" / "monitor").string());
  // Neither a missing directory nor one process's bundle is a convoy's PKI.
  for (const char* bad : {"nowhere", "bundle"}) {
    SCOPED_TRACE(bad);
    std::ofstream(dir / "bad.yaml") << "security: " << bad << "\n";
    try {
      read_launch_file((dir / "bad.yaml").string());
      FAIL() << "a security directory without bundles/ was accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("bad.yaml:1:11: security: "), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("has no bundles/"), std::string::npos) << e.what();
    }
  }
}

TEST(LaunchFile, StateBatchWithSecurityIsRefusedNamingBoth) {
  const fs::path dir = fs::path(::testing::TempDir()) / "launch_state_batch";
  fs::create_directories(dir / "pki" / "bundles");
  std::ofstream(dir / "batch.yaml") << "world: {state_batch: true}\n";
  const LaunchConfig batch = read_launch_file((dir / "batch.yaml").string());
  EXPECT_EQ(batch.state_batch, "true");
  EXPECT_NO_THROW(validate(batch));
  std::ofstream(dir / "auto.yaml") << "security: pki\nworld: {state_batch: auto}\n";
  EXPECT_NO_THROW(validate(read_launch_file((dir / "auto.yaml").string())));  // auto: per robot
  std::ofstream(dir / "yes.yaml") << "world: {state_batch: yes}\n";           // a YAML boolean
  EXPECT_EQ(read_launch_file((dir / "yes.yaml").string()).state_batch, "true");
  std::ofstream(dir / "off.yaml") << "world: {state_batch: Off}\n";
  EXPECT_EQ(read_launch_file((dir / "off.yaml").string()).state_batch, "false");
  std::ofstream(dir / "bad.yaml") << "world: {state_batch: yes please}\n";
  try {
    validate(read_launch_file((dir / "bad.yaml").string()));
    FAIL() << "world.state_batch 'yes please' was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "world.state_batch must be one of auto, true, false (got 'yes please')"),
              std::string::npos)
        << e.what();
  }
  std::ofstream(dir / "secure.yaml") << "security: pki\nworld: {state_batch: true}\n";
  try {
    validate(read_launch_file((dir / "secure.yaml").string()));
    FAIL() << "world.state_batch with security was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("world.state_batch true with security"), std::string::npos)
        << e.what();
  }
}

TEST(Grants, AFollowerReadsItsTargetAndWhenItRetargetsTheChainAhead) {
  LaunchConfig c;
  const FollowerSpec f1 = spec(1), f2 = spec(2, std::nullopt, {"--on-target-lost", "retarget"}),
                     f3 = spec(3, 1, {"--on-target-lost=retarget"}),
                     f4 = spec(4, std::nullopt, {"--on-target-lost", "hold"});
  c.follower_specs = {f1, f2, f3, f4};
  EXPECT_FALSE(retargets(f1));
  EXPECT_TRUE(retargets(f2));
  EXPECT_TRUE(retargets(f3));
  EXPECT_FALSE(retargets(f4));
  EXPECT_EQ(tracked_robots(c, f1), (std::vector<int>{0}));
  EXPECT_EQ(tracked_robots(c, f2), (std::vector<int>{1, 0}));
  EXPECT_EQ(tracked_robots(c, f3), (std::vector<int>{1, 0}));
  EXPECT_EQ(tracked_robots(c, f4), (std::vector<int>{3}));
}

TEST(Grants, OnlySubscribeRulesGrantReading) {
  const std::string doc =
      "<grant><allow_rule><publish><topics><topic>twr/2/cmd</topic></topics></publish>\n"
      "<subscribe><topics><topic>twr/2/state</topic><topic>twr/*/status</topic></topics>"
      "</subscribe></allow_rule></grant>";
  EXPECT_EQ(subscribe_patterns(doc), (std::vector<std::string>{"twr/2/state", "twr/*/status"}));
  EXPECT_TRUE(subscribe_patterns("no rules").empty());
}

TEST(Grants, MissingGrantsNameEachFollowerAndTopic) {
  const fs::path dir = fs::path(::testing::TempDir()) / "launch_grants";
  fs::remove_all(dir);
  const auto grant = [&](const std::string& name, const std::string& topics) {
    fs::create_directories(dir / "bundles" / name);
    std::ofstream(dir / "bundles" / name / "permissions.p7s")
        << "<subscribe><topics>" << topics << "</topics></subscribe>";
  };
  grant("follower-1", "<topic>twr/1/state</topic><topic>twr/0/state</topic>");
  grant("follower-2", "<topic>twr/*</topic>");
  grant("follower-3", "<topic>twr/2/state</topic>");
  LaunchConfig c;
  c.followers = 4;
  c.security = dir.string();
  c.follower_specs = {spec(1), spec(2, std::nullopt, {"--on-target-lost", "retarget"}), spec(3, 1), spec(4)};
  EXPECT_EQ(
      missing_grants(c),
      (std::vector<std::string>{"follower-3 may not read twr/1/state",
                                "follower-4 has no bundle (" +
                                    (dir / "bundles" / "follower-4" / "permissions.p7s").string() +
                                    " not found)"}));
  c.security.clear();
  EXPECT_TRUE(missing_grants(c).empty());  // no security: nothing to grant
}

TEST(LaunchDomain, AboveOneHundredAndOneIsWarnedAbout) {
  EXPECT_EQ(domain_warning(0), "");
  EXPECT_EQ(domain_warning(101), "");  // ports from 32650: below 32768
  EXPECT_THAT(domain_warning(102), HasSubstr("domain 102 uses UDP ports from 32900 up"));
  EXPECT_THAT(domain_warning(232), HasSubstr("ephemeral port range"));
}

TEST(LaunchOutput, AnEarlierRunIsFoundByItsFiles) {
  const fs::path dir =
      fs::temp_directory_path() / ("twr_earlier_run_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  EXPECT_EQ(earlier_run_in(dir.string()), "");  // missing
  fs::create_directories(dir);
  EXPECT_EQ(earlier_run_in(dir.string()), "");  // empty
  std::ofstream(dir / "summary.json") << "{}\n";
  fs::create_directories(dir / "logs");
  EXPECT_EQ(earlier_run_in(dir.string()), "summary.json, logs");
  fs::remove_all(dir);
}

// Every file a run writes (and a forced run removes) shows an earlier run on its own: an
// earlier recording.mcap is not deleted without --force.
TEST(LaunchOutput, EachFileARunWritesIsAnEarlierRunOnItsOwn) {
  const fs::path dir =
      fs::temp_directory_path() / ("twr_earlier_file_" + std::to_string(::getpid()));
  for (const char* name :
       {"world.csv", "monitor.json", "summary.json", "samples.csv", "recording.mcap"}) {
    fs::remove_all(dir);
    fs::create_directories(dir);
    std::ofstream(dir / name) << "x\n";
    EXPECT_EQ(earlier_run_in(dir.string()), name) << name << " alone";
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace twr::launch
