#include "comm/participant.hpp"

#include "comm/rtps_ports.hpp"

#include <arpa/inet.h>
#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastdds/rtps/reader/ReaderDiscoveryInfo.h>
#include <fastdds/rtps/transport/TransportInterface.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/test_UDPv4TransportDescriptor.h>
#include <fastdds/rtps/common/CDRMessage_t.h>
#include <unistd.h>

#include <mutex>
#include <random>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastdds/rtps/writer/WriterDiscoveryInfo.h>
#include <ifaddrs.h>
#include <netinet/in.h>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <sstream>
#include <stdexcept>

#include "comm/participant_core.hpp"
#include "comm/profiles.hpp"

namespace twr::comm {

namespace fdds = eprosima::fastdds::dds;
namespace frtps = eprosima::fastrtps::rtps;
using ReturnCode = eprosima::fastrtps::types::ReturnCode_t;

namespace {

// The IPv4 address of interface `name`, or `name` itself if it is an IPv4 address.
std::string ipv4_of(const std::string& name) {
  in_addr parsed{};
  if (inet_pton(AF_INET, name.c_str(), &parsed) == 1) return name;
  ifaddrs* list = nullptr;
  if (getifaddrs(&list) != 0) throw std::runtime_error("twr::comm: getifaddrs failed");
  std::string found;
  for (ifaddrs* it = list; it != nullptr && found.empty(); it = it->ifa_next) {
    if (it->ifa_addr != nullptr && it->ifa_addr->sa_family == AF_INET && name == it->ifa_name) {
      char text[INET_ADDRSTRLEN] = {};
      const auto* addr = reinterpret_cast<const sockaddr_in*>(it->ifa_addr);
      if (inet_ntop(AF_INET, &addr->sin_addr, text, sizeof text) != nullptr) found = text;
    }
  }
  freeifaddrs(list);
  if (found.empty()) {
    throw std::invalid_argument("twr::comm: interface '" + name + "' has no IPv4 address");
  }
  return found;
}

frtps::Locator_t udpv4_locator(const std::string& address) {
  frtps::Locator_t locator;
  locator.kind = LOCATOR_KIND_UDPv4;
  frtps::IPLocator::setIPv4(locator, address);
  return locator;
}

// This host's shared-memory unicast locator (port 0: Fast DDS assigns it), as the
// profile's SHM transport would announce it. An SHM locator carries a host id that
// only the transport knows, so ask a transport instance (never initialised: no
// segment is opened). Throws std::runtime_error if the profile has no SHM transport.
frtps::LocatorList_t local_shm_locators(const fdds::DomainParticipantQos& qos) {
  for (const auto& descriptor : qos.transport().user_transports) {
    if (std::dynamic_pointer_cast<eprosima::fastdds::rtps::SharedMemTransportDescriptor>(
            descriptor)) {
      std::unique_ptr<eprosima::fastdds::rtps::TransportInterface> shm(
          descriptor->create_transport());
      frtps::LocatorList_t locators;
      if (shm && shm->getDefaultUnicastLocators(locators, 0) && !locators.empty()) {
        return locators;
      }
    }
  }
  throw std::runtime_error(
      "twr::comm: participant profile 'twr-loopback' has no usable SHM "
      "transport for user data");
}

// Applies the run-time part of a transport choice to the XML profile's QoS.
void apply_transport(const Transport& transport, fdds::DomainParticipantQos& qos) {
  auto& wire = qos.wire_protocol();
  if (transport.kind == TransportKind::kLoopback) {
    // User data over SHM only: announcing an SHM unicast locator alone keeps remote
    // writers from also sending each sample over UDP (XML cannot name SHM locators).
    wire.default_unicast_locator_list = local_shm_locators(qos);
  }
  if (transport.kind == TransportKind::kUdpInterface) {
    const std::string address = ipv4_of(transport.interface);
    auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
    udp->interfaceWhiteList = {address};
    udp->maxInitialPeersRange = 32;
    qos.transport().user_transports = {udp};
    qos.transport().use_builtin_transports = false;
    wire.builtin.metatrafficUnicastLocatorList.clear();
    wire.builtin.metatrafficUnicastLocatorList.push_back(udpv4_locator(address));
    wire.builtin.metatrafficMulticastLocatorList.clear();
    wire.default_unicast_locator_list.clear();
    wire.default_unicast_locator_list.push_back(udpv4_locator(address));
    wire.builtin.initialPeersList.clear();
    wire.builtin.initialPeersList.push_back(udpv4_locator(address));
    for (const std::string& peer : transport.peers) {
      in_addr parsed{};
      if (inet_pton(AF_INET, peer.c_str(), &parsed) != 1) {
        throw std::invalid_argument("twr::comm: initial peer '" + peer + "' is not IPv4");
      }
      wire.builtin.initialPeersList.push_back(udpv4_locator(peer));
    }
  }
  if (transport.max_initial_peers != 0) {
    // The descriptors are shared with Fast DDS's profile registry: replace, never edit.
    for (auto& descriptor : qos.transport().user_transports) {
      using Udp = eprosima::fastdds::rtps::UDPv4TransportDescriptor;
      if (auto udp = std::dynamic_pointer_cast<Udp>(descriptor)) {
        auto copy = std::make_shared<Udp>(*udp);
        copy->maxInitialPeersRange = transport.max_initial_peers;
        descriptor = copy;
      }
    }
  }
  if (transport.drop_pct != 0) {
    // Fast DDS's test UDP transport in place of the profile's UDP transport: the same
    // whitelist and peer range, dropping each DATA message of a user writer (every topic's
    // samples; reliable ones are repaired) with probability pct / 100. The draw is ours:
    // the transport's own percentage drops one message in every 100 / pct, which, with
    // discovery's periodic sends, was measured to starve one participant for good.
    // Builtin writers (discovery, liveliness) and heartbeats and acknacks pass.
    using Udp = eprosima::fastdds::rtps::UDPv4TransportDescriptor;
    const double p = transport.drop_pct / 100.0;
    auto rng = std::make_shared<std::pair<std::mutex, std::mt19937_64>>();
    rng->second.seed(static_cast<std::uint64_t>(::getpid()) * 0x9E3779B97F4A7C15ULL + transport.drop_pct);
    for (auto& descriptor : qos.transport().user_transports) {
      if (auto udp = std::dynamic_pointer_cast<Udp>(descriptor)) {
        auto lossy = std::make_shared<eprosima::fastdds::rtps::test_UDPv4TransportDescriptor>();
        lossy->interfaceWhiteList = udp->interfaceWhiteList;
        lossy->maxInitialPeersRange = udp->maxInitialPeersRange;
        lossy->drop_data_messages_filter_ = [rng, p](frtps::CDRMessage_t& msg) {
          // DATA: extraFlags(2) octetsToInlineQos(2) readerId(4) writerId(4); the writer's
          // entity kind is its last octet, builtin ones have both top bits set.
          if (msg.pos + 12 > msg.length) return false;
          if ((msg.buffer[msg.pos + 11] & 0xC0) == 0xC0) return false;
          std::lock_guard lock(rng->first);
          return std::uniform_real_distribution<double>(0.0, 1.0)(rng->second) < p;
        };
        descriptor = lossy;
      }
    }
  }
}

// Multicast discovery on the interface (Transport::multicast): SPDP listens on and
// announces to Fast DDS's default group at the domain's discovery multicast port.
void apply_multicast(int domain_id, fdds::DomainParticipantQos& qos) {
  auto& wire = qos.wire_protocol();
  frtps::Locator_t group = udpv4_locator("239.255.0.1");
  group.port = wire.port.getMulticastPort(static_cast<std::uint32_t>(domain_id));
  wire.builtin.metatrafficMulticastLocatorList.clear();
  wire.builtin.metatrafficMulticastLocatorList.push_back(group);
  wire.builtin.initialPeersList.push_back(group);
}

// Whether `prefix` is a Discovery Server's default one: the server id 0 prefix with any id
// in byte 2 (fast-discovery-server -i ID).
bool is_server_prefix(const frtps::GuidPrefix_t& prefix) {
  frtps::GuidPrefix_t server;
  eprosima::fastdds::rtps::get_server_client_default_guidPrefix(0, server);
  for (std::size_t i = 0; i < frtps::GuidPrefix_t::size; ++i) {
    if (i != 2 && prefix.value[i] != server.value[i]) return false;
  }
  return true;
}

// Client of the Discovery Server at transport.discovery_server (server id 0, the
// guid prefix `fast-discovery-server -i 0` takes).
void apply_discovery_server(const Transport& transport, fdds::DomainParticipantQos& qos) {
  if (transport.kind == TransportKind::kShm) {
    throw std::invalid_argument("twr::comm: a discovery server needs a UDP transport (not shm)");
  }
  const Ipv4Port server_at = parse_ipv4_port(transport.discovery_server);
  auto& discovery = qos.wire_protocol().builtin.discovery_config;
  frtps::RemoteServerAttributes server;
  eprosima::fastdds::rtps::get_server_client_default_guidPrefix(0, server.guidPrefix);
  frtps::Locator_t locator = udpv4_locator(server_at.address);
  locator.port = server_at.port;
  server.metatrafficUnicastLocatorList.push_back(locator);
  discovery.discoveryProtocol = frtps::DiscoveryProtocol_t::CLIENT;
  discovery.m_DiscoveryServers.clear();
  discovery.m_DiscoveryServers.push_back(server);
  qos.wire_protocol().builtin.initialPeersList.clear();
  qos.wire_protocol().builtin.metatrafficMulticastLocatorList.clear();
}

// DDS Security: the builtin plugins, this participant's identity and permissions.
void apply_security(const Security& security, fdds::DomainParticipantQos& qos) {
  const SecurityFiles f = security_files(security);
  const std::pair<const char*, std::string> properties[] = {
      {"dds.sec.auth.plugin", "builtin.PKI-DH"},
      {"dds.sec.auth.builtin.PKI-DH.identity_ca", "file://" + f.identity_ca},
      {"dds.sec.auth.builtin.PKI-DH.identity_certificate", "file://" + f.identity_certificate},
      {"dds.sec.auth.builtin.PKI-DH.private_key", "file://" + f.private_key},
      {"dds.sec.access.plugin", "builtin.Access-Permissions"},
      {"dds.sec.access.builtin.Access-Permissions.permissions_ca", "file://" + f.permissions_ca},
      {"dds.sec.access.builtin.Access-Permissions.governance", "file://" + f.governance},
      {"dds.sec.access.builtin.Access-Permissions.permissions", "file://" + f.permissions},
      {"dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC"},
  };
  for (const auto& [name, value] : properties) {
    qos.properties().properties().emplace_back(name, value);
  }
}

std::string to_text(const frtps::Locator_t& locator) {
  std::ostringstream out;
  out << locator;
  return out.str();
}

}  // namespace

namespace detail {

ParticipantCore::ParticipantCore(int domain_id, std::string name, Transport transport)
    : domain_id_(domain_id), name_(std::move(name)), transport_(std::move(transport)) {
  if (domain_id_ < kMinDomainId || domain_id_ > kMaxDomainId) {
    throw std::invalid_argument("twr::comm: DDS domain id " + std::to_string(domain_id_) +
                                " is outside [" + std::to_string(kMinDomainId) + ", " +
                                std::to_string(kMaxDomainId) + "]");
  }
  const auto path = profiles_path();
  load_profiles(path);
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  const std::string profile = participant_profile(transport_.kind);
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(profile, qos) != ReturnCode::RETCODE_OK) {
    throw std::runtime_error("twr::comm: participant profile '" + profile + "' not found in '" +
                             path.string() + "'");
  }
  qos.name(name_);
  apply_transport(transport_, qos);
  if (transport_.multicast) {
    if (transport_.kind != TransportKind::kUdpInterface) {
      throw std::invalid_argument(
          "twr::comm: multicast discovery needs transport udp:<interface> "
          "(got " +
          to_string(transport_) + ")");
    }
    apply_multicast(domain_id_, qos);
  }
  // A participant whose well-known port is taken moves to the next participant id's, at
  // most mutation_tries times (Fast DDS's default 100): with more than about a hundred
  // participants of one domain on a host, the last ones found no port and never
  // discovered anything. Every id that fits the domain's ports may be tried.
  qos.wire_protocol().builtin.mutation_tries = static_cast<std::uint32_t>(
      std::max(max_participant_ids(domain_id_), static_cast<int>(qos.wire_protocol().builtin.mutation_tries)));
  if (!transport_.discovery_server.empty()) apply_discovery_server(transport_, qos);
  if (transport_.security.enabled()) apply_security(transport_.security, qos);
  participant_ = factory->create_participant(domain_id_, qos, this, fdds::StatusMask::none());
  if (participant_ == nullptr) {
    throw std::runtime_error("twr::comm: create_participant failed (name '" + name_ + "', domain " +
                             std::to_string(domain_id_) + ", profile '" + profile + "'" +
                             (transport_.security.enabled()
                                  ? ", security identity '" + transport_.security.identity +
                                        "' in '" + transport_.security.dir +
                                        "': check the certificates and signed documents"
                                  : std::string()) +
                             ")");
  }
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    const char* what = publisher_ == nullptr ? "create_publisher" : "create_subscriber";
    participant_->delete_contained_entities();
    factory->delete_participant(participant_);
    throw std::runtime_error(std::string("twr::comm: ") + what + " failed in participant '" +
                             name_ + "'");
  }
}

ParticipantCore::~ParticipantCore() {
  participant_->set_listener(nullptr);
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

fdds::Topic* ParticipantCore::topic(const std::string& name, TypeId type) {
  const std::lock_guard lock(topics_mutex_);
  if (auto it = topics_.find(name); it != topics_.end()) return it->second;
  fdds::TypeSupport support = make_type_support(type);
  if (support.register_type(participant_) != ReturnCode::RETCODE_OK) {
    throw std::runtime_error("twr::comm: register_type '" + support.get_type_name() +
                             "' failed for topic '" + name + "'");
  }
  fdds::Topic* topic =
      participant_->create_topic(name, support.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  if (topic == nullptr) {
    throw std::runtime_error("twr::comm: create_topic '" + name + "' (type '" +
                             support.get_type_name() + "') failed");
  }
  topics_.emplace(name, topic);
  return topic;
}

void ParticipantCore::on_participant_discovery(fdds::DomainParticipant* /*participant*/,
                                               frtps::ParticipantDiscoveryInfo&& info) {
  std::ostringstream key;
  key << info.info.m_guid.guidPrefix;
  const std::lock_guard lock(peers_mutex_);
  using Status = frtps::ParticipantDiscoveryInfo;
  if (info.status == Status::DISCOVERED_PARTICIPANT ||
      info.status == Status::CHANGED_QOS_PARTICIPANT) {
    PeerInfo peer;
    peer.name = info.info.m_participantName.to_string();
    peer.guid_prefix = key.str();
    peer.discovery_server = is_server_prefix(info.info.m_guid.guidPrefix);
    for (const auto& l : info.info.metatraffic_locators.unicast)
      peer.metatraffic_locators.push_back(to_text(l));
    for (const auto& l : info.info.metatraffic_locators.multicast)
      peer.metatraffic_locators.push_back(to_text(l));
    for (const auto& l : info.info.default_locators.unicast)
      peer.user_locators.push_back(to_text(l));
    for (const auto& l : info.info.default_locators.multicast)
      peer.user_locators.push_back(to_text(l));
    peers_[key.str()] = std::move(peer);
  } else {
    peers_.erase(key.str());
  }
  peers_cv_.notify_all();
}

namespace {

template <class Locators>
void add_locators(const Locators& list, std::vector<std::string>& out) {
  for (const auto& l : list) out.push_back(to_text(l));
}

// Records a discovered (or changed) endpoint, or forgets a removed one.
template <class ProxyData>
void update_endpoint(std::map<std::string, RemoteEndpoint>& endpoints, const ProxyData& data,
                     bool writer, bool removed, const frtps::GuidPrefix_t& own) {
  if (data.guid().guidPrefix == own) return;  // a participant also "discovers" its own
  std::ostringstream guid;
  guid << data.guid();
  if (removed) {
    endpoints.erase(guid.str());
    return;
  }
  RemoteEndpoint e;
  e.guid = guid.str();
  e.topic = data.topicName().to_string();
  e.writer = writer;
  const auto& sharing = data.m_qos.data_sharing;
  // A writer or reader with data-sharing OFF announces no data-sharing parameter, and
  // the receiving side then defaults the policy to AUTO with no domain ids: only a
  // domain id means the endpoint takes part (Fast DDS's compatibility check loops
  // over them).
  e.data_sharing = sharing.kind() != fdds::OFF && !sharing.domain_ids().empty();
  e.data_sharing_domains = sharing.domain_ids();
  add_locators(data.remote_locators().unicast, e.locators);
  add_locators(data.remote_locators().multicast, e.locators);
  endpoints[e.guid] = std::move(e);
}

}  // namespace

void ParticipantCore::on_publisher_discovery(fdds::DomainParticipant* participant,
                                             frtps::WriterDiscoveryInfo&& info) {
  const std::lock_guard lock(peers_mutex_);
  update_endpoint(endpoints_, info.info, true,
                  info.status == frtps::WriterDiscoveryInfo::REMOVED_WRITER,
                  participant->guid().guidPrefix);
  peers_cv_.notify_all();
}

void ParticipantCore::on_subscriber_discovery(fdds::DomainParticipant* participant,
                                              frtps::ReaderDiscoveryInfo&& info) {
  const std::lock_guard lock(peers_mutex_);
  update_endpoint(endpoints_, info.info, false,
                  info.status == frtps::ReaderDiscoveryInfo::REMOVED_READER,
                  participant->guid().guidPrefix);
  peers_cv_.notify_all();
}

std::vector<RemoteEndpoint> ParticipantCore::remote_endpoints() const {
  const std::lock_guard lock(peers_mutex_);
  std::vector<RemoteEndpoint> out;
  for (const auto& [key, e] : endpoints_) out.push_back(e);
  return out;
}

bool ParticipantCore::wait_for_remote_endpoints(const std::string& topic, std::size_t n,
                                                std::chrono::milliseconds timeout) const {
  std::unique_lock lock(peers_mutex_);
  return peers_cv_.wait_for(lock, timeout, [&] {
    std::size_t count = 0;
    for (const auto& [key, e] : endpoints_) count += e.topic == topic ? 1 : 0;
    return count >= n;
  });
}

std::vector<PeerInfo> ParticipantCore::peers() const {
  const std::lock_guard lock(peers_mutex_);
  std::vector<PeerInfo> out;
  for (const auto& [key, peer] : peers_) out.push_back(peer);
  return out;
}

std::size_t ParticipantCore::peer_count() const {
  const std::lock_guard lock(peers_mutex_);
  return peers_.size();
}

bool ParticipantCore::wait_for_peers(std::size_t n, std::chrono::milliseconds timeout) const {
  std::unique_lock lock(peers_mutex_);
  return peers_cv_.wait_for(lock, timeout, [&] { return peers_.size() >= n; });
}

}  // namespace detail

Participant::Participant(int domain_id, std::string name, Transport transport)
    : core_(std::make_shared<detail::ParticipantCore>(domain_id, std::move(name),
                                                      std::move(transport))) {}
Participant::~Participant() = default;

int Participant::domain_id() const { return core_->domain_id(); }
const std::string& Participant::name() const { return core_->name(); }
const Transport& Participant::transport() const { return core_->transport(); }
std::vector<PeerInfo> Participant::peers() const { return core_->peers(); }
std::size_t Participant::peer_count() const { return core_->peer_count(); }
bool Participant::wait_for_peers(std::size_t n, std::chrono::milliseconds timeout) const {
  return core_->wait_for_peers(n, timeout);
}
std::vector<RemoteEndpoint> Participant::remote_endpoints() const {
  return core_->remote_endpoints();
}
bool Participant::wait_for_remote_endpoints(const std::string& topic, std::size_t n,
                                            std::chrono::milliseconds timeout) const {
  return core_->wait_for_remote_endpoints(topic, n, timeout);
}

bool shares_data(const RemoteEndpoint& a, const RemoteEndpoint& b) {
  if (a.writer == b.writer || !a.data_sharing || !b.data_sharing) return false;
  for (std::uint64_t id : a.data_sharing_domains) {
    for (std::uint64_t other : b.data_sharing_domains) {
      if (id == other) return true;
    }
  }
  return false;
}

}  // namespace twr::comm
