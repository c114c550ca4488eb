#pragma once
// --domain, --transport, discovery and security flags, shared by every DDS program.

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "cli/rt_flags.hpp"
#include "comm/transport.hpp"

namespace twr::cli {

struct DdsFlags {
  int domain = 0;
  std::string transport = "loopback";  ///< loopback | shm | udp-loopback | udp:<interface>
  unsigned max_peers = 0;  ///< UDP discovery: participant ids probed per host; 0 = the XML's 32
  bool multicast = false;  ///< udp:<interface>: multicast discovery too
  std::string discovery_server;  ///< "IPv4:PORT" of a Fast DDS Discovery Server; empty: none
  std::string secure;            ///< DDS Security directory (scripts/make-pki); empty: off
  std::string identity;          ///< identity in `secure`; empty: the process's own
  RtFlags rt;                    ///< --rt-prio, --cpus, --mlockall (apply_rt_flags)
  bool operator==(const DdsFlags&) const = default;
};

/// --domain's largest value (Fast DDS's largest domain id on the default port mapping).
inline constexpr int kMaxDomain = 232;

/// Adds --domain (0..232), --transport, --max-peers, --multicast, --discovery-server,
/// --secure and --identity, and the real-time knobs (cli/rt_flags.hpp: the program applies
/// them with apply_rt_flags before its first participant). The domain defaults to
/// $TWR_DOMAIN when set.
void add_dds_flags(CLI::App& app, DdsFlags& flags);

/// The argv that add_dds_flags parses back into `flags` (flags at their default left out,
/// but --domain, which would otherwise come from $TWR_DOMAIN).
std::vector<std::string> dds_args(const DdsFlags& flags);

/// The participant's transport from the flags; `own_identity` is the identity --secure
/// uses unless --identity names another ("world", "leader", "follower-3", "monitor").
/// Throws cli::BadFlag (cli/exit_codes.hpp) naming the flag and its value.
comm::Transport transport(const DdsFlags& flags, const std::string& own_identity);

/// When a robot's controller runs.
struct LoopFlags {
  double rate = 0.0;                ///< [Hz]; 0 = answer every state
  std::string executor = "listener";  ///< listener | thread
};

/// --rate's largest value [Hz] (twr-convoy checks a follower's rate_hz against it).
inline constexpr double kMaxLoopRateHz = 10000.0;

/// Adds --rate and --executor.
void add_loop_flags(CLI::App& app, LoopFlags& flags);

}  // namespace twr::cli
