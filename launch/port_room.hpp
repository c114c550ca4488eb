#pragma once
// How many UDP discovery ids a convoy's processes probe, and whether the convoy's domain
// has the RTPS ports for them (comm/rtps_ports.hpp).

#include <cstddef>

#include "launch/launch_config.hpp"

namespace twr::launch {

/// Processes a convoy starts besides its followers: world, leader, monitor, and the
/// launcher's own domain probe.
inline constexpr std::size_t kProcessesBesideFollowers = 4;
/// The most participant ids UDP discovery probes per host (more makes SIMPLE discovery's
/// announcements flood the host), and so the largest convoy SIMPLE discovery reaches.
inline constexpr std::size_t kMaxPeerRange = 120;
inline constexpr std::size_t kMaxSimpleFollowers = kMaxPeerRange - kProcessesBesideFollowers - 2;
/// The participant ids every child probes (--max-peers): every process plus a margin of
/// two (a restarted child and a tool watching), at least Fast DDS's default of 32 and at
/// most 120.
std::size_t peer_range(std::size_t followers);

/// Throws std::invalid_argument when the convoy's processes do not fit its domain's
/// ports, naming the largest domain that holds the convoy and the largest convoy the
/// domain holds.
void check_port_room(const LaunchConfig& c);

}  // namespace twr::launch
