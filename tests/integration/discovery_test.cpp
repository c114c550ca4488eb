// How a launched convoy discovers: a Discovery Server the launcher starts, checks and
// stops itself, and a user's own server, which the busy-domain probe must not count.

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>

#include "convoy_fixture.hpp"
#include "launch/discovery.hpp"

namespace twr::test {
namespace {

using namespace std::chrono_literals;

bool bound(int port) {
  std::ifstream f("/proc/net/udp");
  std::stringstream table;
  table << f.rdbuf();
  return launch::udp_port_bound(table.str(), port);
}

class Discovery : public ConvoyTest {};

TEST_F(Discovery, TheLauncherStartsItsOwnServerReportsItAndStopsIt) {
  const auto dir = test_dir("discovery_own");
  ProcessGroup g(dir / "proc");
  g.start("convoy", {TWR_CONVOY_BIN, "run", "--followers", "2", "--lockstep", "--duration", "2",
                     "--discovery", "server", "--domain", test_domain(), "--out-dir", (dir / "out").string()});
  ASSERT_TRUE(g.wait_all(120s)) << g.report();
  ASSERT_EQ(g.exit_code("convoy"), 0) << g.report();
  const std::string out = g.log("convoy");
  const std::string said = "discovery by a Discovery Server of its own at 127.0.0.1:";
  const auto at = out.find(said);
  ASSERT_NE(at, std::string::npos) << out;
  const int port = std::stoi(out.substr(at + said.size()));
  EXPECT_NE(out.find("[discovery-server]"), std::string::npos) << out;  // supervised, logged
  EXPECT_FALSE(bound(port)) << "the server still holds 127.0.0.1:" << port;
  const nlohmann::json j = nlohmann::json::parse(read_file(dir / "out" / "summary.json"));
  EXPECT_EQ(j["steps"], 2001);
  EXPECT_NE(j["discovery"].get<std::string>().find("Discovery Server of its own"), std::string::npos);
  EXPECT_GT(j["launch_to_first_step_s"].get<double>(), 0.0);
  // Through the server the monitor saw the convoy (states; the world waits for its
  // readers). Its command readers can match seconds later (docs/scale.md), so a 2 s run
  // proves nothing about them.
  for (const auto& r : j["robots"]) EXPECT_GT(r["states_received"].get<int>(), 0) << r.dump();
}

TEST_F(Discovery, AUsersServerDoesNotMakeTheDomainLookBusy) {
  const auto dir = test_dir("discovery_users");
  const int port = launch::free_udp_port();
  ProcessGroup g(dir / "proc");
  g.start("server", {TWR_DISCOVERY_SERVER_SCRIPT, "127.0.0.1", std::to_string(port)});
  // Synchronise on the server's socket, not on time.
  const auto until = std::chrono::steady_clock::now() + 20s;
  while (!bound(port) && std::chrono::steady_clock::now() < until && g.exit_code("server") < 0) {
    std::this_thread::sleep_for(20ms);  // poll interval of a bounded wait
  }
  ASSERT_TRUE(bound(port)) << g.report();
  const std::string at = "127.0.0.1:" + std::to_string(port);
  g.start("convoy", {TWR_CONVOY_BIN, "run", "--followers", "1", "--lockstep", "--duration", "1",
                     "--discovery-server", at, "--domain", test_domain(), "--out-dir", (dir / "out").string()});
  ASSERT_TRUE(g.wait_for("convoy", 120s)) << g.report();
  const std::string out = g.log("convoy");
  EXPECT_EQ(out.find("is in use by"), std::string::npos) << out;
  ASSERT_EQ(g.exit_code("convoy"), 0) << g.report();
  EXPECT_NE(out.find("discovery by the Discovery Server at " + at), std::string::npos) << out;
}

}  // namespace
}  // namespace twr::test
