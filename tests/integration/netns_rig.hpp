#pragma once
// The network-namespace rig of the across-hosts tests (hosts_test.cpp,
// hosts_launch_test.cpp): three namespaces ("hosts") a, b, c, each joined by a veth pair
// to a bridge in a fourth "switch" namespace, so the root namespace is never touched.
// Host i has 10.77.0.<i+1>/24 on its eth0. Root only. The namespaces are named after the
// test's domain ("twr<domain>-a") and removed on every path: a failed setup removes what
// it made, the destructor removes them when a test ends or fails (killing what still
// runs in them), and the ctest fixture hosts.cleanup does the same after a run that was
// killed (a timeout).

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "process_group.hpp"

namespace twr::test {

constexpr const char* kIp = "/usr/sbin/ip";

// Runs a shell command; its stdout.
inline std::string capture(const std::string& command) {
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
  // Whatever still runs in a namespace (the test's own programs: one that outlived a
  // failed check) is killed first; deleting the name would leave it running unseen.
  void remove() {
    for (const char* h : {"a", "b", "c", "sw"}) {
      const std::string name = ns(h);
      std::system((std::string(kIp) + " netns pids " + name + " 2>/dev/null | xargs -r kill -9; " +
                   kIp + " netns del " + name + " 2>/dev/null")
                      .c_str());
    }
  }

  std::string prefix_;
  std::string bridge_kind_;
  bool ok_ = false;
  std::string error_;
};

// The namespaces of this test's domain that exist ("twr156-sw", ...).
inline std::vector<std::string> own_namespaces() {
  std::vector<std::string> out;
  std::istringstream names(capture(std::string(kIp) + " netns list"));
  std::string name, rest;
  while (names >> name && std::getline(names, rest)) {
    if (name.rfind("twr" + test_domain() + "-", 0) == 0) out.push_back(name);
  }
  return out;
}

}  // namespace twr::test
