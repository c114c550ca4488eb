// A convoy across hosts: three network namespaces ("hosts") on one bridge, each joined
// by a veth pair to a fourth "switch" namespace that holds the bridge, so the root
// namespace is never touched. The world runs on host a (10.77.0.1), the leader on b
// (10.77.0.2), the followers on c (10.77.0.3), over UDP on their own interface: once with
// multicast discovery, once through a Fast DDS Discovery Server on host a
// (scripts/discovery-server). Root only: without it, or when the namespaces cannot be
// made, the test skips with the reason (GTEST_SKIP; ctest prints it after its run).
// The namespaces are removed on every path: a failed setup removes what it made, the
// destructor removes them when a test ends or fails, and the ctest fixture
// hosts.cleanup removes them after a run that was killed (a timeout).

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <utility>

#include "convoy_fixture.hpp"
#include "netns_rig.hpp"

namespace twr::test {
namespace {

using namespace std::chrono_literals;

// Not a ConvoyTest: its /dev/shm check before and after would see other users' files;
// no process here may map one at all (checked while the convoy runs).
class AcrossHosts : public ::testing::Test {
 protected:
  void SetUp() override {
    if (geteuid() != 0) {
      GTEST_SKIP() << skip_note("network namespaces need root (euid " + std::to_string(geteuid()) +
                                ")");
    }
  }

  // The convoy on hosts a (world), b (leader), c (followers 1, 2), each with `dds` flags.
  void run_convoy(const std::string& name, const std::vector<std::string>& dds, bool server) {
    Hosts hosts;
    if (!hosts.ok()) {
      GTEST_SKIP() << skip_note("cannot create network namespaces: " + hosts.error());
    }
    const auto dir = test_dir(name);
    const auto record = dir / "live.csv";
    ProcessGroup g(dir);
    const auto with = [&](std::vector<std::string> argv) {
      argv.insert(argv.end(), {"--transport", "udp:eth0", "--domain", test_domain()});
      argv.insert(argv.end(), dds.begin(), dds.end());
      return argv;
    };
    if (server) {
      g.start("server", hosts.on("a", {TWR_DISCOVERY_SERVER_SCRIPT, Hosts::address(0), "11811"}));
    }
    g.start("world", hosts.on("a", with({TWR_SIM_BIN, "--scenario", "line", "--followers", "2",
                                         "--rate", "100", "--duration", "8", "--start-timeout",
                                         "30", "--record", record.string()})));
    g.start("leader",
            hosts.on("b", with({TWR_LEADER_BIN, "--profile", "circle", "--radius", "3"})));
    for (const char* id : {"1", "2"}) {
      g.start(std::string("follower-") + id, hosts.on("c", with({TWR_FOLLOWER_BIN, "--id", id})));
    }
    // While the convoy runs: every UDP socket of the three hosts is on the host's own
    // address or a wildcard / multicast receive socket (Fast DDS binds those to any).
    const auto end = std::chrono::steady_clock::now() + 40s;
    while (std::chrono::steady_clock::now() < end &&
           read_file(dir / "world.log").find("every endpoint matched") == std::string::npos) {
      std::this_thread::sleep_for(100ms);
    }
    for (int i = 0; i < 3; ++i) {
      const auto sockets = hosts.udp_sockets(i);
      EXPECT_FALSE(sockets.empty()) << "host " << Hosts::kNames[i];
      for (const std::string& s : sockets) {
        const bool own = s.rfind(Hosts::address(i) + ":", 0) == 0;
        const bool any = s.rfind("0.0.0.0:", 0) == 0 || s.rfind("*:", 0) == 0;
        const bool group = s.rfind("239.255.0.1:", 0) == 0;
        EXPECT_TRUE(own || any || group) << "host " << Hosts::kNames[i] << " has a socket on " << s;
      }
      const auto shm = hosts.shm_mapped(i);
      EXPECT_TRUE(shm.empty()) << "host " << Hosts::kNames[i]
                               << " maps shared memory: " << shm.front();
    }
    ASSERT_TRUE(g.wait_for("world", 60s)) << g.report();
    ASSERT_TRUE(g.wait_for("leader", 15s)) << g.report();
    ASSERT_TRUE(g.wait_for("follower-1", 15s) && g.wait_for("follower-2", 15s)) << g.report();
    ASSERT_EQ(g.exit_code("world"), 0) << g.report();
    for (int i = 0; i < 3; ++i) EXPECT_GT(hosts.rx_bytes(i), 10000) << "host " << Hosts::kNames[i];

    const Record rec = parse_record(read_file(record));
    ASSERT_EQ(rec.robots.size(), 3u);
    for (int id = 1; id <= 2; ++id) {
      const Sample& last = rec.robots.at(id).back();
      EXPECT_LT(std::hypot(last.x_e, last.y_e), 0.1) << "follower " << id;
      EXPECT_GT(
          std::hypot(last.x - rec.robots.at(id).front().x, last.y - rec.robots.at(id).front().y),
          1.0);
    }
    // The world's loop latency (its state stamp -> the command answering it, both on
    // the world's clock) is the round trip across hosts.
    const std::string log = g.log("world");
    const std::smatch m = [&] {
      std::smatch found;
      std::regex_search(
          log, found, std::regex("loop latency \\(state published -> command received\\) [^\\n]*"));
      return found;
    }();
    ASSERT_FALSE(m.empty()) << log;
    std::printf("round trip across hosts (%s): %s\n", name.c_str(), m.str().c_str());
  }
};

// A setup that fails half-way (after the switch namespace exists) removes what it made
// at once, and the test skips normally (its destructors run: nothing is left mounted).
TEST_F(AcrossHosts, AFailedSetupRemovesWhatItMadeAndSkips) {
  {
    const Hosts hosts;
    if (!hosts.ok())
      GTEST_SKIP() << skip_note("cannot create network namespaces: " + hosts.error());
    EXPECT_EQ(own_namespaces().size(), 4u);
  }
  EXPECT_TRUE(own_namespaces().empty()) << "left: " << own_namespaces().front();
  const Hosts broken("twr-no-such-link-kind");
  ASSERT_FALSE(broken.ok());
  EXPECT_NE(broken.error().find("twr-no-such-link-kind"), std::string::npos) << broken.error();
  EXPECT_TRUE(own_namespaces().empty()) << "left: " << own_namespaces().front();
}

TEST_F(AcrossHosts, ConvoyConvergesWithMulticastDiscovery) {
  run_convoy("hosts_multicast", {"--multicast"}, false);
}

TEST_F(AcrossHosts, ConvoyConvergesThroughADiscoveryServer) {
  run_convoy("hosts_server", {"--discovery-server", Hosts::address(0) + ":11811"}, true);
}

}  // namespace
}  // namespace twr::test
