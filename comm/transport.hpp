// transport.hpp: the choice of network reach for a Participant (docs/design.md
// "Transports and network reach"). The default stays on this host: loopback-only
// discovery, shared memory for data. Reaching other hosts is an explicit choice
// (kUdpInterface).
#pragma once

#include <optional>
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

// DDS Security with Fast DDS's builtin plugins (PKI-DH authentication, Access-Permissions,
// AES-GCM-GMAC). `dir` is a directory made by scripts/make-pki:
//   dir/ca/cert.pem                  identity CA and permissions CA
//   dir/governance.p7s               governance, signed by the CA
//   dir/<identity>/cert.pem key.pem  this participant's identity
//   dir/<identity>/permissions.p7s   its permissions, signed by the CA
// Empty `dir`: security off.
struct Security {
  std::string dir;
  std::string identity;  // "world", "leader", "follower-<id>", "monitor"
  bool enabled() const { return !dir.empty(); }
};

// The files of a Security, in the order Fast DDS's properties name them.
struct SecurityFiles {
  std::string identity_ca, identity_certificate, private_key;
  std::string permissions_ca, governance, permissions;
};
// Throws std::invalid_argument naming the file if one is missing.
SecurityFiles security_files(const Security& security);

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
  // of participants on one host (the default of 4 breaks at 5+: docs/design.md
  // "Fast DDS behaviour the design relies on").
  unsigned max_initial_peers = 0;
  // kUdpLoopback only: the chance in percent that Fast DDS's test UDP transport drops a
  // DATA message of a user writer on send (0: the plain UDP transport). Loss on the real
  // RTPS path: best-effort samples are lost, reliable ones repaired.
  unsigned drop_pct = 0;
  // kUdpInterface only: also discover by multicast (SPDP on Fast DDS's default group
  // 239.255.0.1) on the interface. Off by default: multicast leaves this host.
  bool multicast = false;
  // "IPv4:PORT" of a Fast DDS Discovery Server (fast-discovery-server -i 0 -l IP -p
  // PORT): the participant is its client and discovers only through it. Empty: off.
  // UDP kinds and kLoopback (its discovery is UDP); not kShm.
  std::string discovery_server;
  Security security;

  static Transport loopback() { return {}; }
  static Transport shm() { return of(TransportKind::kShm); }
  static Transport udp_loopback() { return of(TransportKind::kUdpLoopback); }
  static Transport udp_interface(std::string name, std::vector<std::string> peers = {}) {
    Transport t = of(TransportKind::kUdpInterface);
    t.interface = std::move(name);
    t.peers = std::move(peers);
    return t;
  }
  static Transport of(TransportKind kind) {
    Transport t;
    t.kind = kind;
    return t;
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
// without security allows it: data-sharing bypasses every transport, so with it on,
// "shm" or "udp" would not be what carries the data, and it bypasses the crypto
// plugin too.
bool allows_data_sharing(const Transport& transport);

// An IPv4 UDP endpoint, "A.B.C.D:PORT".
struct Ipv4Port {
  std::string address;
  unsigned port = 0;
};
// Parses "A.B.C.D:PORT" (port 1-65535); nullopt if the text is not that.
std::optional<Ipv4Port> try_parse_ipv4_port(std::string_view text);
// As try_parse_ipv4_port; throws std::invalid_argument naming the text.
Ipv4Port parse_ipv4_port(std::string_view text);

}  // namespace twr::comm
