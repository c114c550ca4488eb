// Every shipped launch file, run in lockstep: the convoy never runs into itself.
// (Long files are cut short with --duration; the stop-and-go file runs whole.)

#include <nlohmann/json.hpp>
#include <string>

#include "convoy_fixture.hpp"

namespace twr::test {
namespace {

using namespace std::chrono_literals;

class LaunchFiles : public ConvoyTest {
 protected:
  // Runs launch/<name>.yaml in lockstep on this test's domain; returns its summary.
  nlohmann::json run(const std::string& name, const std::string& duration = "") {
    const auto dir = test_dir("launch_file_" + name);
    ProcessGroup g(dir / "proc");
    std::vector<std::string> argv{TWR_CONVOY_BIN,
                                  "run",
                                  std::string(TWR_LAUNCH_DIR) + "/" + name + ".yaml",
                                  "--lockstep",
                                  "--no-dashboard",
                                  "--domain",
                                  test_domain(),
                                  "--out-dir",
                                  (dir / "out").string()};
    if (!duration.empty()) argv.insert(argv.end(), {"--duration", duration});
    g.start("convoy", argv);
    EXPECT_TRUE(g.wait_all(280s)) << g.report();
    EXPECT_EQ(g.exit_code("convoy"), 0) << g.report();  // a collision exits 3
    return nlohmann::json::parse(read_file(dir / "out" / "summary.json"));
  }
  static void expect_clear(const nlohmann::json& summary, double radius = 0.15) {
    ASSERT_TRUE(summary.contains("min_distance_m")) << summary.dump();
    EXPECT_GE(summary["min_distance_m"].get<double>(), 2.0 * radius) << summary.dump();
  }
};

TEST_F(LaunchFiles, StopAndGo) { expect_clear(run("stop_and_go")); }
TEST_F(LaunchFiles, FigureEight) { expect_clear(run("figure8")); }
TEST_F(LaunchFiles, Demo) { expect_clear(run("demo", "40")); }
TEST_F(LaunchFiles, ChainOfTwenty) { expect_clear(run("chain20", "10")); }
// The paper's point robots converge onto each other by design (radius 0): the run must
// complete; its closest approach is the tracking error itself.
TEST_F(LaunchFiles, Paper) { EXPECT_TRUE(run("paper").contains("min_distance_m")); }

}  // namespace
}  // namespace twr::test
