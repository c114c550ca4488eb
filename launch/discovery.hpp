#pragma once
// How a launched convoy's processes discover each other. Fast DDS's SIMPLE discovery
// (every participant announces itself to every participant id of every peer address) is
// the default for small convoys; above kSimpleDiscoveryMaxFollowers the launcher starts a
// Fast DDS Discovery Server of its own (fast-discovery-server, through the project's
// discovery-server script: UDP on loopback only) and every child is its client. A user's
// own server (discovery_server: IP:PORT) is used as it is and not started.

#include <cstddef>
#include <string>

#include "launch/launch_config.hpp"
#include "launch/supervisor.hpp"

namespace twr::launch {

/// The largest convoy that discovers by SIMPLE discovery under `discovery: auto`.
inline constexpr std::size_t kSimpleDiscoveryMaxFollowers = 40;

struct DiscoveryPlan {
  bool start_server = false;  ///< the launcher starts (and stops) a server of its own
  std::string server;         ///< "IP:PORT" every child discovers through; empty: SIMPLE
  std::string why;            ///< said at start: "SIMPLE discovery (3 followers)"
};

/// The plan for `c` (c.discovery: auto | simple | server; c.discovery_server: a user's
/// server). `free_port` is a UDP port on 127.0.0.1 for a server the launcher starts.
DiscoveryPlan plan_discovery(const LaunchConfig& c, int free_port);

/// A UDP port on 127.0.0.1 that nothing holds now (the kernel's pick). Throws
/// std::runtime_error when no socket can be bound.
int free_udp_port();

/// Whether /proc/net/udp's text `table` lists a socket bound to 127.0.0.1:`port`.
bool udp_port_bound(const std::string& table, int port);

/// The child that runs the launcher's own server on 127.0.0.1:`port`.
ChildSpec discovery_server_child(int port);

/// Waits until the server child binds its port (output pumped through `sup`), for at most
/// `timeout_ms`. Throws std::runtime_error when it exits or never binds, naming its log.
void wait_for_server(Supervisor& sup, int port, int timeout_ms, const std::string& log);

}  // namespace twr::launch
