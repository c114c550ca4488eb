// The twr-design command run as a child process: output, JSON, PNGs and bad input (exit 2,
// naming the flag and value).

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>

namespace twr::design {
namespace {

struct Outcome {
  int code = -1;
  std::string out;  // stdout
  std::string all;  // stdout and stderr
};

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Runs twr-design with `args` (a shell command line), stdout and stderr to files named
// after the test (ctest runs tests side by side).
Outcome run(const std::string& args) {
  const std::string base = ::testing::TempDir() + "twr_design_" +
                           ::testing::UnitTest::GetInstance()->current_test_info()->name();
  const int status = std::system(
      (std::string(TWR_DESIGN_BIN) + " " + args + " >" + base + ".out 2>" + base + ".err").c_str());
  Outcome o;
  o.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  o.out = read_text(base + ".out");
  o.all = o.out + read_text(base + ".err");
  return o;
}

TEST(DesignCommand, GainsPrintsTableIRow1a) {
  const Outcome r = run("gains --tau 1 --zeta 0.2 --omega-n 10 --u-b 1");
  EXPECT_EQ(r.code, 0) << r.all;
  for (const char* needle : {"[          0        100          4 ]", "-2 + j9.79796", "-1",
                             "dominant: the first-order part", "u_b k22 = 100 > 0: holds"}) {
    EXPECT_NE(r.out.find(needle), std::string::npos) << needle << "\n" << r.out;
  }
}

TEST(DesignCommand, GainsJsonAndStepPlot) {
  const std::string dir = ::testing::TempDir() + "twr_design_step";
  std::filesystem::remove_all(dir);
  const Outcome r = run("gains --json --plot " + dir);
  ASSERT_EQ(r.code, 0) << r.all;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["K"][0][0].get<double>(), 10.0, 1e-12);  // 2c by default
  EXPECT_NEAR(j["K"][1][2].get<double>(), 14.0, 1e-12);
  EXPECT_EQ(j["dominant"], "second-order");
  EXPECT_GT(std::filesystem::file_size(dir + "/step_response.png"), 1000u);
}

TEST(DesignCommand, ACriterionFailureNamesTheCriterionAndTheFlags) {
  const Outcome r = run("gains --tau -0.5");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.all.find("--tau -0.5"), std::string::npos) << r.all;
  EXPECT_NE(r.all.find("stability criterion (30) k11 > 0 fails"), std::string::npos) << r.all;
}

TEST(DesignCommand, RoaJsonParsesAndMapsAreDrawn) {
  const std::string dir = ::testing::TempDir() + "twr_design_roa";
  std::filesystem::remove_all(dir);
  const Outcome r =
      run("roa --controller 2c --compare 3c --reference straight,paper --n-xy 3 "
          "--n-psi 3 --horizon 2 --json --png " +
          dir);
  ASSERT_EQ(r.code, 0) << r.all;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["runs"].size(), 4u);
  EXPECT_EQ(j["runs"][0]["controller"], "2c");
  EXPECT_EQ(j["runs"][1]["controller"], "3c");
  EXPECT_EQ(j["runs"][2]["reference"], "paper");
  EXPECT_EQ(j["grid"]["cells"], 27);
  EXPECT_NEAR(j["max_wheel_speed"].get<double>(), 1.5, 1e-12);
  for (const auto& run : j["runs"]) {
    const double f = run["fraction_converged"].get<double>();
    EXPECT_GE(f, 0.0);
    EXPECT_LE(f, 1.0);
  }
  for (const char* png : {"roa_straight_xy.png", "roa_paper_xy.png", "roa_psi_y.png"}) {
    EXPECT_GT(std::filesystem::file_size(dir + "/" + png), 1000u) << png;
  }
}

TEST(DesignCommand, BadInputExitsTwoNamingTheFlagAndValue) {
  struct Case {
    const char* args;
    const char* needle;
  };
  for (const Case& c :
       {Case{"roa --n-xy 0", "--n-xy"}, Case{"roa --reference zigzag", "zigzag"},
        Case{"roa --controller 9z", "unknown controller '9z'"},
        Case{"roa --saturate maybe", "maybe"}, Case{"roa --band -1", "--band"},
        Case{"roa --compare 7q", "unknown controller '7q'"},
        Case{"roa --horizon 0.0001 --dt 0.001", "--horizon 0.0001"},
        Case{"tune --min-roa 1.5", "--min-roa"}, Case{"tune --tau-range 2,1", "--tau-range"},
        Case{"gains --omega-n abc", "--omega-n"}, Case{"frobnicate", "frobnicate"}}) {
    SCOPED_TRACE(c.args);
    const Outcome r = run(c.args);
    EXPECT_EQ(r.code, 2) << r.all;
    EXPECT_NE(r.all.find(c.needle), std::string::npos) << r.all;
  }
}

TEST(DesignCommand, HelpShowsDefaults) {
  const Outcome r = run("roa --help");
  EXPECT_EQ(r.code, 0);
  for (const char* needle : {"--band", "0.01", "--horizon", "--saturate", "--jobs", "--png"}) {
    EXPECT_NE(r.all.find(needle), std::string::npos) << needle;
  }
}

}  // namespace
}  // namespace twr::design
