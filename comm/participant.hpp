// participant.hpp: the RAII owner of one Fast DDS DomainParticipant.
//
// A Participant loads the QoS profiles file (profiles.hpp), creates the DDS
// participant from the transport's XML profile, names it, and owns one Publisher
// and one Subscriber for the Writers and Readers created on it. Writers and Readers
// share ownership of the underlying entities, so destruction order does not matter:
// the last owner deletes every contained entity, then the participant.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "comm/transport.hpp"

namespace twr::comm {

// Valid DDS domain ids with Fast DDS's default port mapping (7400 + 250 * domain
// + offsets must stay below 65536).
inline constexpr int kMinDomainId = 0;
inline constexpr int kMaxDomainId = 232;

// A remote participant as discovered: its name and the locators it announced, as
// text ("UDPv4:[127.0.0.1]:7411", "SHM:[...]:...").
struct PeerInfo {
  std::string name;
  std::string guid_prefix;  // e.g. "01.0f.a3.7c.2e.5d.00.00.01.00.00.00"
  std::vector<std::string> metatraffic_locators;  // discovery (unicast and multicast)
  std::vector<std::string> user_locators;         // user data (unicast and multicast)
  // A Fast DDS Discovery Server (its GUID prefix is a server's default, 44.53.<id>.5f...):
  // infrastructure, not a member of a convoy.
  bool discovery_server = false;
};

// A remote DataWriter or DataReader as discovered (EDP): what it announced, which is
// what this participant's endpoints decide their delivery path from.
struct RemoteEndpoint {
  std::string guid;   // e.g. "01.0f.a3.7c.2e.5d.00.00.01.00.00.00|0.0.1.3"
  std::string topic;  // "twr/1/state"
  bool writer = false;  // false: a reader
  // It announced data-sharing (kind not OFF, at least one data-sharing domain id).
  // Fast DDS delivers a sample by data-sharing only if writer and reader both have
  // it on and share a domain id (see shares_data()).
  bool data_sharing = false;
  std::vector<std::uint64_t> data_sharing_domains;
  // User-data locators it can be reached at (its own, else its participant's), as
  // text: "UDPv4:[127.0.0.1]:7413", "SHM:[...]:...".
  std::vector<std::string> locators;
};

// True if a writer and a reader (as announced) would use data-sharing between them.
bool shares_data(const RemoteEndpoint& a, const RemoteEndpoint& b);

namespace detail {
class ParticipantCore;  // comm/participant_core.hpp; Fast DDS types live there
}

class Participant {
 public:
  // Creates a participant named `name` (e.g. "twr-follower-3") on `domain_id`.
  // Throws std::invalid_argument if domain_id is outside [0, 232] (the value is in
  // the message) or if a kUdpInterface interface has no IPv4 address; throws
  // std::runtime_error naming what failed if the profiles file is missing or any
  // DDS entity cannot be created.
  Participant(int domain_id, std::string name, Transport transport = {});
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;
  Participant(Participant&&) noexcept = default;
  Participant& operator=(Participant&&) noexcept = default;

  int domain_id() const;
  const std::string& name() const;
  const Transport& transport() const;

  // Remote participants currently discovered (same domain). Thread-safe.
  std::vector<PeerInfo> peers() const;
  std::size_t peer_count() const;
  // Waits until at least n remote participants are discovered; false on timeout.
  bool wait_for_peers(std::size_t n, std::chrono::milliseconds timeout) const;

  // Writers and readers of other participants currently discovered (same domain;
  // this participant's own are left out). Thread-safe.
  std::vector<RemoteEndpoint> remote_endpoints() const;
  // Waits until at least n remote endpoints on `topic` are discovered; false on timeout.
  bool wait_for_remote_endpoints(const std::string& topic, std::size_t n,
                                 std::chrono::milliseconds timeout) const;

  // For Writer/Reader only.
  const std::shared_ptr<detail::ParticipantCore>& core() const { return core_; }

 private:
  std::shared_ptr<detail::ParticipantCore> core_;
};

}  // namespace twr::comm
