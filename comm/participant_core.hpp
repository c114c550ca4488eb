// participant_core.hpp: internal to twr_comm (not for processes). The Fast DDS
// entities behind a Participant, shared with its Writers and Readers.
#pragma once

#include <condition_variable>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <map>
#include <mutex>
#include <string>

#include "comm/participant.hpp"
#include "comm/types.hpp"

namespace twr::comm::detail {

namespace fdds = eprosima::fastdds::dds;
using ReturnCode = eprosima::fastrtps::types::ReturnCode_t;

class ParticipantCore : public fdds::DomainParticipantListener {
 public:
  // Throws as Participant's constructor does.
  ParticipantCore(int domain_id, std::string name, Transport transport);
  // Deletes every contained entity (writers, readers, topics, publisher,
  // subscriber), then the participant.
  ~ParticipantCore() override;
  ParticipantCore(const ParticipantCore&) = delete;
  ParticipantCore& operator=(const ParticipantCore&) = delete;

  // The topic `name` of type `type`, created (and the type registered) on first use.
  // Throws std::runtime_error naming the topic if it cannot be created or exists
  // with another type.
  fdds::Topic* topic(const std::string& name, TypeId type);

  fdds::DomainParticipant* dds() const { return participant_; }
  fdds::Publisher* publisher() const { return publisher_; }
  fdds::Subscriber* subscriber() const { return subscriber_; }

  int domain_id() const { return domain_id_; }
  const std::string& name() const { return name_; }
  const Transport& transport() const { return transport_; }

  std::vector<PeerInfo> peers() const;
  std::size_t peer_count() const;
  bool wait_for_peers(std::size_t n, std::chrono::milliseconds timeout) const;

  std::vector<RemoteEndpoint> remote_endpoints() const;
  bool wait_for_remote_endpoints(const std::string& topic, std::size_t n,
                                 std::chrono::milliseconds timeout) const;

  void on_participant_discovery(fdds::DomainParticipant* participant,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override;
  void on_publisher_discovery(fdds::DomainParticipant* participant,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override;
  void on_subscriber_discovery(fdds::DomainParticipant* participant,
                               eprosima::fastrtps::rtps::ReaderDiscoveryInfo&& info) override;

 private:
  int domain_id_;
  std::string name_;
  Transport transport_;
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;

  std::mutex topics_mutex_;
  std::map<std::string, fdds::Topic*> topics_;

  mutable std::mutex peers_mutex_;
  mutable std::condition_variable peers_cv_;
  std::map<std::string, PeerInfo> peers_;  // keyed by GUID prefix text
  std::map<std::string, RemoteEndpoint> endpoints_;  // keyed by GUID text; peers_mutex_
};

// The Fast DDS type support of a twr type.
fdds::TypeSupport make_type_support(TypeId type);

}  // namespace twr::comm::detail
