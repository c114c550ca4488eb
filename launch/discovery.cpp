#include "launch/discovery.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "launch/programs.hpp"

namespace twr::launch {

DiscoveryPlan plan_discovery(const LaunchConfig& c, int free_port) {
  const std::size_t n = followers_of(c).size();
  const std::string count = std::to_string(n) + " follower" + (n == 1 ? "" : "s");
  DiscoveryPlan p;
  const std::string from = std::to_string(kStateBatchMinFollowers);
  if (c.state_batch == "auto") {
    p.state_batch = n >= kStateBatchMinFollowers && c.security.empty();
    p.state_batch_why =
        (p.state_batch ? "batched states on twr/world/states (" + count + ", from " + from
                       : "per-robot state topics (" + count +
                             (c.security.empty() ? ", batched from " + from : "; with security")) +
        " under auto)";
  } else {
    p.state_batch = c.state_batch == "true";
    p.state_batch_why = p.state_batch
                            ? "batched states on twr/world/states (world.state_batch true)"
                            : "per-robot state topics (world.state_batch false)";
  }
  if (c.transport == "loopback" && n > kSharedMemoryMaxFollowers) {
    p.transport = "udp-loopback";
    p.transport_why = "udp-loopback instead of loopback: " + count + ", more than the " +
                      std::to_string(kSharedMemoryMaxFollowers) +
                      " whose data goes by shared memory (give transport: shm to keep it)";
  }
  if (!c.discovery_server.empty()) {
    p.server = c.discovery_server;
    p.why = "the Discovery Server at " + c.discovery_server;
    return p;
  }
  const bool server = c.discovery == "server" || (c.discovery == "auto" && n > kSimpleDiscoveryMaxFollowers);
  if (!server) {
    p.why = "SIMPLE discovery (" + count +
            (c.discovery == "auto" ? ", up to " + std::to_string(kSimpleDiscoveryMaxFollowers) + " under auto" : "") +
            ")";
    return p;
  }
  p.start_server = true;
  p.server = "127.0.0.1:" + std::to_string(free_port);
  p.why = "a Discovery Server of its own at " + p.server + " (" + count +
          (c.discovery == "auto" ? ", more than " + std::to_string(kSimpleDiscoveryMaxFollowers) + " under auto" : "") +
          ")";
  if (n > kSimpleDiscoveryMaxFollowers) p.nice = kLargeConvoyNice;
  return p;
}

ConvoyWaits convoy_waits(std::size_t followers) {
  const double n = static_cast<double>(followers);
  return {std::max(60.0, 0.6 * n), std::max(5.0, 0.1 * n)};
}

int free_udp_port() {
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  if (fd < 0) throw std::runtime_error("no UDP socket for the Discovery Server's port");
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  socklen_t len = sizeof a;
  const bool ok = bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0 &&
                  getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) == 0;
  close(fd);
  if (!ok) throw std::runtime_error("cannot bind a UDP port on 127.0.0.1 for the Discovery Server");
  return ntohs(a.sin_port);
}

bool udp_port_bound(const std::string& table, int port) {
  // "  sl  local_address rem_address ...": local_address is AABBCCDD:PPPP, the address in
  // the kernel's byte order (127.0.0.1 reads 0100007F on little-endian machines).
  char want[16];
  const in_addr_t loopback = htonl(INADDR_LOOPBACK);
  std::snprintf(want, sizeof want, "%08X:%04X", static_cast<unsigned>(loopback), static_cast<unsigned>(port));
  std::istringstream in(table);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    std::string slot, local;
    if (fields >> slot >> local && local == want) return true;
  }
  return false;
}

ChildSpec discovery_server_child(int port, int nice) {
  ChildSpec s{"discovery-server",
              {find_program("twr-discovery-server", TWR_DISCOVERY_SERVER_SCRIPT), "127.0.0.1", std::to_string(port)},
              Restart::kNever,
              false};
  s.nice = nice;
  return s;
}

void wait_for_server(Supervisor& sup, int port, int timeout_ms, const std::string& log) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  for (;;) {
    std::ifstream f("/proc/net/udp");
    std::stringstream table;
    table << f.rdbuf();
    if (udp_port_bound(table.str(), port)) return;
    sup.poll(50);
    if (!sup.running("discovery-server")) {
      throw std::runtime_error("the Discovery Server " + sup.exit_of("discovery-server").describe() +
                               " before it bound 127.0.0.1:" + std::to_string(port) + " (see " + log + ")");
    }
    if (std::chrono::steady_clock::now() > until) {
      throw std::runtime_error("the Discovery Server did not bind 127.0.0.1:" + std::to_string(port) + " within " +
                               std::to_string(timeout_ms / 1000) + " s (see " + log + ")");
    }
  }
}

}  // namespace twr::launch
