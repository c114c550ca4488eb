// The programs' command lines: help, and clear errors naming the flag and value. None of
// these start DDS (each fails or exits before creating a participant).

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "process_group.hpp"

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

TEST(CommandLine, BadInputIsNamedAndExitsNonZero) {
  struct Case {
    std::vector<std::string> argv;
    std::string needle;
  };
  const std::vector<Case> cases{
      {{TWR_SIM_BIN, "--dt", "0.01"}, "--dt is for --lockstep and --offline"},
      {{TWR_SIM_BIN, "--offline", "--controller", "9z"}, "unknown controller '9z'"},
      {{TWR_SIM_BIN, "--offline", "--tau", "-1"}, "k11 > 0 fails: k11 = -1"},
      {{TWR_SIM_BIN, "--offline", "--dt", "0"}, "--dt"},
      {{TWR_LEADER_BIN, "--profile", "circle", "--radius", "0"}, "circle.radius"},
      {{TWR_LEADER_BIN, "--profile", "waypoints"}, "--profile waypoints needs --waypoints FILE"},
      {{TWR_FOLLOWER_BIN, "--id", "2", "--target", "2"}, "--target must differ from --id (2)"},
      {{TWR_FOLLOWER_BIN, "--id", "1", "--gap-m", "1", "--d0", "2"}, "excludes"},
      {{TWR_FOLLOWER_BIN, "--id", "1", "--transport", "carrier-pigeon"}, "carrier-pigeon"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.needle);
    const Outcome r = run_program("bad", c.argv);
    EXPECT_NE(r.code, 0);
    EXPECT_NE(r.output.find(c.needle), std::string::npos) << r.output;
  }
}

TEST(CommandLine, BadDiscoveryAndSecurityFlagsAreNamedAndExitWithTwo) {
  struct Case {
    std::vector<std::string> argv;
    std::string needle;
  };
  const std::vector<Case> cases{
      {{TWR_FOLLOWER_BIN, "--id", "1", "--secure", "/nonexistent/pki"},
       "--secure: '/nonexistent/pki' has no governance.p7s"},
      {{TWR_SIM_BIN, "--discovery-server", "10.0.0.1"}, "'10.0.0.1' is not A.B.C.D:PORT"},
      {{TWR_FOLLOWER_BIN, "--id", "1", "--multicast"},
       "--multicast needs --transport udp:<interface>"},
      {{TWR_LEADER_BIN, "--identity", "world"}, "--identity world needs --secure DIR"},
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
