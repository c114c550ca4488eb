// The programs' command lines and configuration files: help, and clear errors naming the
// field and value with exit code 2. None of these start DDS (each fails or exits before
// creating a participant); the launcher starts no child.

#include <gtest/gtest.h>

#include <cctype>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "process_group.hpp"
#include "twr/version.hpp"

namespace twr::test {
namespace {

using namespace std::chrono_literals;

struct Outcome {
  int code;
  std::string output;
};

Outcome run_program(const std::string& name, const std::vector<std::string>& argv) {
  const auto dir = test_dir("cli_" + name);
  ProcessGroup g(dir);
  g.start(name, argv);
  EXPECT_TRUE(g.wait_all(30s));
  return {g.exit_code(name), g.log(name)};
}

TEST(CommandLine, EveryProgramHasHelp) {
  for (const char* bin : {TWR_SIM_BIN, TWR_LEADER_BIN, TWR_FOLLOWER_BIN}) {
    const Outcome r = run_program("help", {bin, "--help"});
    EXPECT_EQ(r.code, 0) << bin;
    EXPECT_NE(r.output.find("--domain"), std::string::npos) << r.output;
  }
}

TEST(CommandLine, EveryProgramPrintsItsVersionAndTheFastDdsItRunsOn) {
  struct Program {
    const char* name;
    const char* bin;
    bool dds;
  };
  const Program programs[] = {
      {"twr-sim", TWR_SIM_BIN, true},           {"twr-leader", TWR_LEADER_BIN, true},
      {"twr-follower", TWR_FOLLOWER_BIN, true}, {"twr-monitor", TWR_MONITOR_BIN, true},
      {"twr-convoy", TWR_CONVOY_BIN, true},     {"twr-bench", TWR_BENCH_BIN, true},
      {"twr-design", TWR_DESIGN_BIN, true},     {"twr-plot", TWR_PLOT_BIN, false},
      {"twr-paper", TWR_PAPER_BIN, false}};
  for (const Program& p : programs) {
    const Outcome r = run_program("version", {p.bin, "--version"});
    EXPECT_EQ(r.code, 0) << p.name << ": " << r.output;
    // First line "<program> <project version>" (what help2man reads).
    EXPECT_EQ(r.output.substr(0, r.output.find('\n')), std::string(p.name) + " " + kVersion)
        << r.output;
    // The Fast DDS loaded at run time (the library's own file), and the headers' version.
    const bool names_fastdds = r.output.find("\nFast DDS 2.") != std::string::npos &&
                               r.output.find("libfastrtps.so.2.") != std::string::npos &&
                               r.output.find("built with 2.") != std::string::npos;
    EXPECT_EQ(names_fastdds, p.dds) << p.name << ": " << r.output;
  }
}

TEST(CommandLine, EveryProgramHasAManPageMadeFromItsHelp) {
#ifndef TWR_MAN_DIR
  GTEST_SKIP() << skip_note("configured with TWR_MAN_PAGES=OFF (help2man not found)");
#else
  for (const char* name : {"twr-sim", "twr-leader", "twr-follower", "twr-monitor", "twr-convoy",
                           "twr-plot", "twr-bench", "twr-design", "twr-paper"}) {
    const std::string page =
        read_file(std::filesystem::path(TWR_MAN_DIR) / (name + std::string(".1")));
    ASSERT_FALSE(page.empty()) << name << ".1 was not made (help2man)";
    std::string upper = name;
    for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    EXPECT_NE(page.find(".TH " + upper + " \"1\""), std::string::npos) << page.substr(0, 300);
    EXPECT_NE(page.find(std::string(name) + " " + kVersion), std::string::npos) << name;
    EXPECT_NE(page.find("\\-\\-help"), std::string::npos) << name;  // the options, from --help
  }
  // A program with subcommands shows each one's options too.
  const std::string convoy = read_file(std::filesystem::path(TWR_MAN_DIR) / "twr-convoy.1");
  EXPECT_NE(convoy.find(".SS \"twr-convoy run\""), std::string::npos) << convoy;
  EXPECT_NE(convoy.find("--out-dir"), std::string::npos) << convoy;
  const std::string design = read_file(std::filesystem::path(TWR_MAN_DIR) / "twr-design.1");
  EXPECT_NE(design.find(".SS \"twr-design tune\""), std::string::npos) << design;
#endif
}

// A file of this test's with `text`, for the programs that read YAML.
std::string write(const std::filesystem::path& dir, const std::string& name,
                  const std::string& text) {
  std::filesystem::create_directories(dir);
  std::ofstream(dir / name) << text;
  return (dir / name).string();
}

TEST(CommandLine, BadConfigurationIsNamedAndExitsWith2) {
  struct Case {
    std::vector<std::string> argv;
    std::string needle;
  };
  const auto dir = test_dir("cli_files");
  const std::string robots =
      write(dir, "robots.yaml", "robots:\n  - {id: 0, pose: [0, 0, 0], colour: red}\n");
  const std::string world_key = write(dir, "world_key.yaml", "robots: []\nrobot_radiu: 1\n");
  const std::string points = write(dir, "points.yaml", "points: [[0, 0], [1, 0]]\nspeed: 2\n");
  const std::string convoy_key =
      write(dir, "convoy_key.yaml", "world:\n  mode: lockstep\n  colour: red\n");
  const std::string convoy_gap = write(dir, "convoy_gap.yaml", "followers: {gap_s: -1}\n");
  const std::string convoy_dt = write(dir, "convoy_dt.yaml", "world: {dt: 0}\n");
  const std::string convoy_ctrl = write(dir, "convoy_ctrl.yaml", "followers: {controller: 7x}\n");
  const std::string convoy_bad =
      write(dir, "convoy_bad.yaml", "world: {mode: lockstep\nleader: [\n");
  const std::string self_target =
      write(dir, "self.yaml", "robots:\n  - {id: 0, pose: [0, 0, 0]}\n  - {id: 1, target: 1, pose: [1, 0, 0]}\n");
  const std::string fraction_id = write(dir, "fraction.yaml", "robots:\n  - {id: 3.7, pose: [0, 0, 0]}\n");
  const std::string convoy_count = write(dir, "convoy_count.yaml", "followers: {count: 100000}\n");
  const std::string convoy_short =
      write(dir, "convoy_short.yaml", "world: {mode: lockstep, dt: 0.01, duration_s: 0.001}\n");
  const std::string out = "--out-dir=" + (dir / "convoy_out").string();
  const std::vector<Case> cases{
      {{TWR_SIM_BIN, "--dt", "0.01"}, "--dt is for --lockstep and --offline"},
      {{TWR_SIM_BIN, "--offline", "--controller", "9z"}, "unknown controller '9z'"},
      {{TWR_SIM_BIN, "--offline", "--tau", "-1"}, "--tau -1 --zeta "},
      {{TWR_SIM_BIN, "--offline", "--tau", "-1"}, "k11 > 0 fails: k11 = -1"},
      {{TWR_SIM_BIN, "--offline", "--tau", "0"}, "--tau 0 "},
      {{TWR_SIM_BIN, "--offline", "--dt", "0"}, "--dt"},
      {{TWR_SIM_BIN, "--lockstep", "--dt", "-0.001"}, "--dt"},
      {{TWR_SIM_BIN, "--rate", "0"}, "--rate"},
      {{TWR_SIM_BIN, "--robots", robots}, "robots.yaml:2:30: unknown key 'colour' in robots[0]"},
      {{TWR_SIM_BIN, "--robots", world_key}, "unknown key 'robot_radiu'"},
      {{TWR_LEADER_BIN, "--profile", "circle", "--radius", "0"}, "circle.radius"},
      {{TWR_LEADER_BIN, "--profile", "waypoints"}, "--profile waypoints needs --waypoints FILE"},
      {{TWR_LEADER_BIN, "--profile", "waypoints", "--waypoints", points},
       "points.yaml:2:1: unknown key 'speed'"},
      {{TWR_FOLLOWER_BIN, "--id", "2", "--target", "2"}, "--target must differ from --id (2)"},
      {{TWR_FOLLOWER_BIN, "--id", "1", "--gap-m", "1", "--d0", "2"}, "excludes"},
      {{TWR_FOLLOWER_BIN, "--id", "1", "--transport", "carrier-pigeon"}, "carrier-pigeon"},
      {{TWR_FOLLOWER_BIN, "--id", "1", "--zeta", "-0.5"}, "k23 > 0 fails"},
      {{TWR_FOLLOWER_BIN, "--id", "1", "--c1", "0"}, "--c1 must be finite and > 0 (got 0)"},
      {{TWR_FOLLOWER_BIN, "--id", "1", "--controller", "4a"}, "unknown controller '4a'"},
      {{TWR_FOLLOWER_BIN, "--id", "1", "--gap-s", "-1"}, "--gap-s"},
      {{TWR_FOLLOWER_BIN, "--id", "1", "--d0", "-0.5"}, "--d0"},
      {{TWR_FOLLOWER_BIN, "--id", "1", "--rate", "-1"}, "--rate"},
      {{TWR_FOLLOWER_BIN, "--id", "1", "--colour", "red"}, "--colour"},
      {{TWR_FOLLOWER_BIN, "--id", "1", "--silence-timeout", "-5"}, "--silence-timeout"},
      {{TWR_LEADER_BIN, "--start-timeout", "0"}, "--start-timeout"},
      {{TWR_SIM_BIN, "--lockstep", "--silence-timeout", "0"}, "--silence-timeout"},
      {{TWR_MONITOR_BIN, "--headless"}, "--headless needs --duration S or --until-finished"},
      {{TWR_CONVOY_BIN, "run", convoy_key, out},
       "convoy_key.yaml:3:3: unknown key 'colour' in world"},
      {{TWR_CONVOY_BIN, "run", convoy_gap, out}, "followers.gap_s must be a number >= 0 (got -1)"},
      {{TWR_CONVOY_BIN, "run", convoy_dt, out}, "world.dt must be a number > 0 (got 0)"},
      {{TWR_CONVOY_BIN, "run", convoy_ctrl, out}, "followers.controller must be one of"},
      {{TWR_CONVOY_BIN, "run", convoy_bad, out}, "YAML syntax error"},
      {{TWR_CONVOY_BIN, "run", "--followers", "0", out}, "--followers"},
      // Numbers that overflow a conversion, or a run that would never end.
      {{TWR_SIM_BIN, "--cmd-timeout", "1e10"}, "--cmd-timeout: Value 1e10 not in range"},
      {{TWR_SIM_BIN, "--remove-after", "1e10"}, "--remove-after: Value 1e10 not in range"},
      {{TWR_SIM_BIN, "--duration", "0"}, "--duration 0 s makes 0 steps of 0.005 s"},
      {{TWR_SIM_BIN, "--lockstep", "--dt", "0.01", "--duration", "0.001"}, "--duration 0.001 s makes 0 steps"},
      {{TWR_SIM_BIN, "--robots", self_target}, "robot 1 tracks itself"},
      {{TWR_SIM_BIN, "--robots", fraction_id}, "robots[0].id must be a whole number in 0..1000000 (got 3.7)"},
      {{TWR_CONVOY_BIN, "run", "--grace", "1e300", out},
       "--grace: must be a number > 0 and <= 3600 s, as grace_s in a launch file (got '1e300')"},
      {{TWR_CONVOY_BIN, "run", convoy_count, out}, "followers.count must be an integer in 1..250 (got 100000)"},
      {{TWR_CONVOY_BIN, "run", convoy_short, out}, "world.duration_s must be at least one step of 0.01 s"},
      {{TWR_BENCH_BIN, "secure", "--modes", "secure,tcp"}, "secure --modes: unknown mode 'tcp' in 'secure,tcp'"},
      {{TWR_BENCH_BIN, "secure", "--modes", "shm,secure-udp"}, "secure --modes 'shm,secure-udp' must include secure"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.needle);
    const Outcome r = run_program("bad", c.argv);
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find(c.needle), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("processes on domain"), std::string::npos)
        << "the launcher started children";
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "convoy_out" / "logs"))
      << "the launcher started children";
}

TEST(CommandLine, BadDiscoveryAndSecurityFlagsAreNamedAndExitWithTwo) {
  // A bundle is one identity: --identity cannot pick another one in it.
  const std::filesystem::path bundle = std::filesystem::path(TWR_TEST_TMP) / "cli_bundle";
  std::filesystem::create_directories(bundle);
  std::ofstream(bundle / "cert.pem") << "x";
  struct Case {
    std::vector<std::string> argv;
    std::string needle;
  };
  const std::vector<Case> cases{
      {{TWR_FOLLOWER_BIN, "--id", "1", "--secure", "/nonexistent/pki"},
       "--secure: '/nonexistent/pki' is neither a bundle (no cert.pem) nor a directory of "
       "bundles (no bundles/)"},
      {{TWR_FOLLOWER_BIN, "--id", "1", "--secure", bundle.string(), "--identity", "follower-2"},
       "--identity follower-2 needs --secure OUT_DIR (the directory of bundles); '" +
           bundle.string() + "' is one bundle"},
      {{TWR_SIM_BIN, "--discovery-server", "10.0.0.1"}, "'10.0.0.1' is not A.B.C.D:PORT"},
      {{TWR_FOLLOWER_BIN, "--id", "1", "--multicast"},
       "--multicast needs --transport udp:<interface>"},
      {{TWR_LEADER_BIN, "--identity", "world"}, "--identity world needs --secure DIR"},
      // The permissions grant states per robot topic: no batch topic under security.
      {{TWR_SIM_BIN, "--state-batch", "--secure", bundle.string()},
       "--state-batch with --secure '" + bundle.string() + "'"},
      {{TWR_FOLLOWER_BIN, "--id", "1", "--state-batch", "--secure", bundle.string()},
       "--state-batch with --secure '" + bundle.string() + "'"},
      {{TWR_LEADER_BIN, "--state-batch", "--secure", bundle.string()},
       "--state-batch with --secure '" + bundle.string() + "'"},
      {{TWR_MONITOR_BIN, "--headless", "--until-finished", "--state-batch", "--secure",
        bundle.string()},
       "--state-batch with --secure '" + bundle.string() + "'"},
      // Ports past 65535: refused before Fast DDS starts (it would fail inside).
      {{TWR_SIM_BIN, "--domain", "232", "--max-peers", "106"},
       "--max-peers 106 on --domain 232: participant ids up to 105 need UDP port 65621, past "
       "65535; domain 232 holds at most 63 ids, and the largest domain for 106 is 231"},
      {{TWR_CONVOY_BIN, "run", "--followers", "100", "--domain", "232", "--lockstep", "--out-dir",
        std::string(TWR_TEST_TMP) + "/cli_ports"},
       "domain 232 has no room for 100 followers: their 106 UDP discovery ids need ports up to "
       "65621, past 65535; the largest domain for this convoy is 231, and domain 232 holds at "
       "most 57 followers"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.needle);
    const Outcome r = run_program("bad_dds", c.argv);
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.output.find(c.needle), std::string::npos) << r.output;
  }
}

}  // namespace
}  // namespace twr::test
