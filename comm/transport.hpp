// transport.hpp: the choice of network reach for a Participant (DESIGN.md "Network
// reach"). The default stays on this machine: loopback-only discovery, shared memory
// for data. Reaching other hosts is an explicit choice (kUdpInterface).
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace twr::comm {

// What carries user data (state, cmd, status, roster) between processes of this host:
//   kLoopback     data-sharing where Fast DDS can use it (plain, bounded types with
//                 PREALLOCATED history: state and cmd), else the SHM transport
//   kShm          the SHM transport; data-sharing off
//   kUdp*         UDP datagrams; data-sharing off, no SHM transport
// (Two participants in one process use Fast DDS's intra-process delivery whatever
// the transport.)
enum class TransportKind {
  kLoopback,      // default: UDPv4 127.0.0.1 discovery, user data by data-sharing / SHM
  kShm,           // shared memory transport only (discovery and data), no data-sharing
  kUdpLoopback,   // UDPv4 on 127.0.0.1 only (discovery and data), no data-sharing
  kUdpInterface,  // UDPv4 on one named interface (discovery and data), no data-sharing
};

struct Transport {
  TransportKind kind = TransportKind::kLoopback;
  // kUdpInterface only: an interface name ("eth0", resolved to its IPv4 address at
  // participant creation) or an IPv4 address ("192.168.1.7").
  std::string interface;
  // kUdpInterface only: further unicast initial peers (IPv4 addresses of other
  // hosts). Multicast stays off, so other hosts are found only through these.
  std::vector<std::string> peers;
  // UDP kinds: participant ids probed per initial peer address (Fast DDS's
  // maxInitialPeersRange). 0 keeps the XML value (32). Must be at least the number
  // of participants on one host (DESIGN.md: the default of 4 breaks at 5+).
  unsigned max_initial_peers = 0;
  // kUdpLoopback only: percentage of RTPS DATA and DATA_FRAG messages (samples of every
  // topic) Fast DDS's test UDP transport drops on send (0: the plain UDP transport).
  // Loss on the real RTPS path: best-effort samples are lost, reliable ones repaired.
  unsigned drop_pct = 0;

  static Transport loopback() { return {}; }
  static Transport shm() { return {TransportKind::kShm, {}, {}, 0}; }
  static Transport udp_loopback() { return {TransportKind::kUdpLoopback, {}, {}, 0}; }
  static Transport udp_interface(std::string name, std::vector<std::string> peers = {}) {
    return {TransportKind::kUdpInterface, std::move(name), std::move(peers), 0};
  }
};

// Parses a flag value: "loopback" | "shm" | "udp-loopback" | "lossy-udp:<pct>" (UDP on
// 127.0.0.1 dropping pct % of messages, 1..99) | "udp:<interface>".
// Throws std::invalid_argument naming the value otherwise.
Transport parse_transport(std::string_view text);

// The inverse of parse_transport (peers not included).
std::string to_string(const Transport& transport);

// The XML participant profile a transport starts from (see qos_profiles.xml).
const char* participant_profile(TransportKind kind);

// Whether endpoints on this transport may use Fast DDS data-sharing (its
// DataSharingQosPolicy stays AUTO) or have it switched off (OFF). Only kLoopback
// allows it: data-sharing bypasses every transport, so with it on, "shm" or "udp"
// would not be what carries the data.
bool allows_data_sharing(TransportKind kind);

}  // namespace twr::comm
