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

/// The largest convoy whose user data goes by shared memory under the default transport
/// (loopback): above it the launcher switches the convoy to udp-loopback. With 250
/// followers on 2 cores, Fast DDS's shared-memory locks timed out while the host was
/// saturated ("Interprocess mutex timeout"), and the world aborted; over UDP the same
/// convoy ran (docs/scale.md, `twr-bench scale --followers 250 --lockstep`).
inline constexpr std::size_t kSharedMemoryMaxFollowers = 100;

/// The smallest convoy whose states go batched under `world.state_batch: auto` (one
/// twr/world/states sample per step): in every run of 16 followers or more measured
/// (docs/scale.md, "Batched states") the step loop's median was 0.53-0.82x the per-robot
/// topics', with less CPU per follower. A secured convoy keeps per-robot topics.
inline constexpr std::size_t kStateBatchMinFollowers = 16;

/// The niceness of the world and of the launcher's own Discovery Server in a convoy that
/// needs the server: both do work in proportion to the chain, and with an equal share of
/// a saturated host discovery did not finish (docs/scale.md). Needs CAP_SYS_NICE; without
/// it they run at the launcher's priority and their logs say so.
inline constexpr int kLargeConvoyNice = -10;

/// Every process's wait for its first sample, and the lockstep wait for an answer, in a
/// convoy of `followers`: at least the defaults (60 s, 5 s), and 0.6 s and 0.1 s per
/// follower (with 250 followers on two cores, discovery took 31 s and one lockstep step
/// over UDP more than 5 s: docs/scale.md).
struct ConvoyWaits {
  double start_s = 60.0, silence_s = 5.0;
};
ConvoyWaits convoy_waits(std::size_t followers);

struct DiscoveryPlan {
  bool start_server = false;  ///< the launcher starts (and stops) a server of its own
  std::string server;         ///< "IP:PORT" every child discovers through; empty: SIMPLE
  std::string why;            ///< said at start: "SIMPLE discovery (3 followers)"
  /// The transport the children use instead of the configured one (empty: as configured),
  /// and why.
  std::string transport, transport_why;
  int nice = 0;  ///< the world's and the launcher's server's niceness (0: as the launcher)
  /// Whether every child runs --state-batch, and why ("batched states (20 followers, from
  /// 16 under auto)").
  bool state_batch = false;
  std::string state_batch_why;
};

/// The plan for `c` (c.discovery: auto | simple | server; c.discovery_server: a user's
/// server). `free_port` is a UDP port on 127.0.0.1 for a server the launcher starts.
DiscoveryPlan plan_discovery(const LaunchConfig& c, int free_port);

/// A UDP port on 127.0.0.1 that nothing holds now (the kernel's pick). Throws
/// std::runtime_error when no socket can be bound.
int free_udp_port();

/// Whether /proc/net/udp's text `table` lists a socket bound to 127.0.0.1:`port`.
bool udp_port_bound(const std::string& table, int port);

/// The child that runs the launcher's own server on 127.0.0.1:`port`, at niceness `nice`.
ChildSpec discovery_server_child(int port, int nice = 0);

/// Waits until the server child binds its port (output pumped through `sup`), for at most
/// `timeout_ms`. Throws std::runtime_error when it exits or never binds, naming its log.
void wait_for_server(Supervisor& sup, int port, int timeout_ms, const std::string& log);

}  // namespace twr::launch
