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

namespace twr::test {
namespace {

using namespace std::chrono_literals;

constexpr const char* kIp = "/usr/sbin/ip";

// Runs a shell command; its stdout.
std::string capture(const std::string& command) {
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), &pclose);
  std::string out;
  if (!pipe) return out;
  char buffer[512];
  while (std::fgets(buffer, sizeof buffer, pipe.get()) != nullptr) out += buffer;
  return out;
}

// The namespaces of one test, named after its domain ("twr<domain>-a"); removed on
// destruction (which removes their veths and the bridge too), also when a test fails.
class Hosts {
 public:
  static constexpr const char* kNames[3] = {"a", "b", "c"};

  // `bridge_kind`: the switch's link type (an unknown one makes the setup fail, for the
  // test of that path).
  explicit Hosts(std::string bridge_kind = "bridge")
      : prefix_("twr" + test_domain() + "-"), bridge_kind_(std::move(bridge_kind)) {
    remove();  // left over by a killed run of this test
    try {
      make();
    } catch (...) {
      ok_ = false;
      error_ = "an exception while making the namespaces";
    }
    if (!ok_) remove();  // a half-made set is removed at once
  }
  ~Hosts() { remove(); }
  Hosts(const Hosts&) = delete;
  Hosts& operator=(const Hosts&) = delete;

  bool ok() const { return ok_; }
  const std::string& error() const { return error_; }
  std::string ns(const std::string& host) const { return prefix_ + host; }
  static std::string address(int i) { return "10.77.0." + std::to_string(i + 1); }

  // argv run inside host `host`'s namespace.
  std::vector<std::string> on(const std::string& host, std::vector<std::string> argv) const {
    argv.insert(argv.begin(), {kIp, "netns", "exec", ns(host)});
    return argv;
  }

  // Bytes received on host i's interface.
  long long rx_bytes(int i) const {
    return std::atoll(capture(std::string(kIp) + " netns exec " + ns(kNames[i]) +
                              " cat /sys/class/net/eth0/statistics/rx_bytes")
                          .c_str());
  }

  // /dev/shm files mapped by the processes of host i (none: UDP carries everything).
  std::vector<std::string> shm_mapped(int i) const {
    std::vector<std::string> out;
    std::istringstream pids(capture(std::string(kIp) + " netns pids " + ns(kNames[i])));
    std::string pid;
    while (pids >> pid) {
      std::istringstream maps(read_file("/proc/" + pid + "/maps"));
      std::string line;
      while (std::getline(maps, line)) {
        if (line.find("/dev/shm/") != std::string::npos) out.push_back(pid + ": " + line);
      }
    }
    return out;
  }

  // Local addresses of the UDP sockets open in host i's namespace ("10.77.0.1:7412").
  std::vector<std::string> udp_sockets(int i) const {
    std::vector<std::string> out;
    const std::string text =
        capture(std::string(kIp) + " netns exec " + ns(kNames[i]) + " ss -uanH");
    std::istringstream lines(text);
    std::string line;
    while (std::getline(lines, line)) {
      std::istringstream f(line);
      std::string state, recv, send, local;
      if (f >> state >> recv >> send >> local) out.push_back(local);
    }
    return out;
  }

 private:
  // The switch with its bridge, then each host with its veth on the bridge.
  void make() {
    ok_ = run("netns add " + ns("sw"));
    ok_ = ok_ &&
          run("-n " + ns("sw") + " link add br0 type " + bridge_kind_ + " mcast_snooping 0") &&
          run("-n " + ns("sw") + " link set br0 up");
    for (int i = 0; ok_ && i < 3; ++i) {
      const std::string h = ns(kNames[i]), port = std::string("p") + kNames[i];
      ok_ = run("netns add " + h) &&
            run("-n " + h + " link add eth0 type veth peer name " + port + " netns " + ns("sw")) &&
            run("-n " + ns("sw") + " link set " + port + " master br0") &&
            run("-n " + ns("sw") + " link set " + port + " up") &&
            run("-n " + h + " addr add " + address(i) + "/24 dev eth0") &&
            run("-n " + h + " link set eth0 up") && run("-n " + h + " link set lo up") &&
            run("-n " + h + " route add 224.0.0.0/4 dev eth0");
    }
  }
  bool run(const std::string& args) {
    const std::string command = std::string(kIp) + " " + args + " 2>&1";
    const std::string out = capture(command + "; echo \"rc=$?\"");
    if (out.find("rc=0") != std::string::npos) return true;
    error_ = "'" + command + "': " + out;
    return false;
  }
  void remove() {
    for (const char* h : {"a", "b", "c", "sw"}) {
      std::system((std::string(kIp) + " netns del " + ns(h) + " 2>/dev/null").c_str());
    }
  }

  std::string prefix_;
  std::string bridge_kind_;
  bool ok_ = false;
  std::string error_;
};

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

// The namespaces of this test's domain that exist ("twr156-sw", ...).
std::vector<std::string> own_namespaces() {
  std::vector<std::string> out;
  std::istringstream names(capture(std::string(kIp) + " netns list"));
  std::string name, rest;
  while (names >> name && std::getline(names, rest)) {
    if (name.rfind("twr" + test_domain() + "-", 0) == 0) out.push_back(name);
  }
  return out;
}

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
