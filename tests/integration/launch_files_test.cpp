// Every shipped launch file, run in lockstep with `twr-convoy test`: the file's own
// expectations (launch/*.yaml expect:, e.g. no two robots within 0.3 m, checked during the
// run) must all hold. (Long files are cut short with --duration, the figure-eights a few
// seconds after their last follower's first lobe switch; the stop-and-go file runs whole.)

#include <nlohmann/json.hpp>
#include <string>

#include "convoy_fixture.hpp"

namespace twr::test {
namespace {

using namespace std::chrono_literals;

class LaunchFiles : public ConvoyTest {
 protected:
  // Tests launch/<name>.yaml in lockstep on this test's domain: exit 0 (every expectation
  // holds); returns its summary.
  nlohmann::json run(const std::string& name, const std::string& duration = "") {
    const auto dir = test_dir("launch_file_" + name);
    ProcessGroup g(dir / "proc");
    std::vector<std::string> argv{
        TWR_CONVOY_BIN, "test",           std::string(TWR_LAUNCH_DIR) + "/" + name + ".yaml",
        "--lockstep",   "--no-dashboard", "--domain",
        test_domain(),  "--out-dir",      (dir / "out").string()};
    if (!duration.empty()) argv.insert(argv.end(), {"--duration", duration});
    g.start("convoy", argv);
    EXPECT_TRUE(g.wait_all(280s)) << g.report();
    // 3: an expectation failed (the table in the report says which, robot and figure).
    EXPECT_EQ(g.exit_code("convoy"), 0) << g.report();
    EXPECT_NE(g.log("convoy").find(" expectations hold\n"), std::string::npos) << g.report();
    EXPECT_EQ(g.log("convoy").find("FAIL"), std::string::npos) << g.report();
    return nlohmann::json::parse(read_file(dir / "out" / "summary.json"));
  }
};

TEST_F(LaunchFiles, StopAndGo) { run("stop_and_go"); }
// The leader switches lobes at about 20 s (a circle of 3 m at 1 m/s and the start ramp),
// the fourth follower about 4 s later.
TEST_F(LaunchFiles, FigureEight) { run("figure8", "28"); }
// Likewise (2.5 m at 0.8 m/s): the leader at about 20.4 s, the third follower by 24 s.
TEST_F(LaunchFiles, Demo) { run("demo", "28"); }
TEST_F(LaunchFiles, ChainOfTwenty) { run("chain20", "6"); }
// The paper's point robots converge onto each other by design (radius 0): its file checks
// convergence, not the closest approach.
TEST_F(LaunchFiles, Paper) { run("paper"); }

}  // namespace
}  // namespace twr::test
