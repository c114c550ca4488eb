#include "launch/port_room.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "comm/rtps_ports.hpp"

namespace twr::launch {

namespace {
constexpr std::size_t kPeerMargin = 2;
constexpr std::size_t kMinPeerRange = 32;
}  // namespace

std::size_t peer_range(std::size_t followers) {
  return std::clamp(followers + kProcessesBesideFollowers + kPeerMargin, kMinPeerRange, kMaxPeerRange);
}

void check_port_room(const LaunchConfig& c) {
  const std::size_t followers = followers_of(c).size();
  if (c.discovery == "simple" && c.discovery_server.empty() && followers > kMaxSimpleFollowers) {
    throw std::invalid_argument("discovery simple reaches at most " + std::to_string(kMaxSimpleFollowers) +
                                " followers (it probes " + std::to_string(kMaxPeerRange) +
                                " participant ids per host; got " + std::to_string(followers) +
                                "): use discovery auto or server");
  }
  const int ids = static_cast<int>(peer_range(followers));
  const int room = comm::max_participant_ids(c.domain);
  if (ids <= room) return;
  // The largest convoy whose peer range fits the domain.
  std::size_t fit = 0;
  while (static_cast<int>(peer_range(fit + 1)) <= room && fit + 1 < followers) ++fit;
  std::string msg = "domain " + std::to_string(c.domain) + " has no room for " +
                    std::to_string(followers) + " followers: their " + std::to_string(ids) +
                    " UDP discovery ids need ports up to " +
                    std::to_string(comm::highest_rtps_port(c.domain, ids)) + ", past " +
                    std::to_string(comm::kMaxUdpPort) + "; the largest domain for this convoy is " +
                    std::to_string(comm::max_domain_for(ids));
  if (static_cast<int>(peer_range(0)) <= room) {
    msg += ", and domain " + std::to_string(c.domain) + " holds at most " + std::to_string(fit) +
           " followers";
  }
  throw std::invalid_argument(msg);
}

}  // namespace twr::launch
