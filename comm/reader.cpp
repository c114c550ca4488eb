#include "comm/reader.hpp"

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <stdexcept>

#include "comm/endpoint_util.hpp"
#include "comm/participant_core.hpp"
#include "comm/profiles.hpp"

namespace twr::comm::detail {

struct ReaderBase::Impl : public fdds::DataReaderListener {
  std::shared_ptr<ParticipantCore> core;
  fdds::DataReader* reader = nullptr;
  std::string topic;
  ErasedCallback on_data;
  std::function<void(std::uint32_t)> on_deadline_missed;
  fdds::TypeSupport type;
  void* scratch = nullptr;  // listener thread only: the sample handed to on_data
  MatchedSet matched;       // the matched writers

  ~Impl() override {
    if (scratch != nullptr) type.delete_data(scratch);
  }

  void on_data_available(fdds::DataReader* r) override {
    fdds::SampleInfo info;
    while (r->take_next_sample(scratch, &info) == ReturnCode::RETCODE_OK) {
      if (info.valid_data) {
        const auto& guid = info.sample_identity.writer_guid();
        on_data(scratch, SampleOrigin{guid_key(guid), prefix_key(guid.guidPrefix)});
      }
    }
  }

  void on_subscription_matched(fdds::DataReader* /*r*/, const fdds::SubscriptionMatchedStatus& status) override {
    matched.update(status.last_publication_handle, status.current_count_change, status.current_count);
  }

  void on_requested_deadline_missed(fdds::DataReader* /*r*/,
                                    const fdds::RequestedDeadlineMissedStatus& status) override {
    if (on_deadline_missed) on_deadline_missed(static_cast<std::uint32_t>(status.total_count));
  }
};

ReaderBase::ReaderBase(const Participant& participant, TypeId type, const std::string& topic,
                       const std::string& profile, ReaderOptions options, ErasedCallback on_data)
    : impl_(std::make_unique<Impl>()) {
  impl_->core = participant.core();
  impl_->topic = topic;
  impl_->on_data = std::move(on_data);
  impl_->on_deadline_missed = std::move(options.on_deadline_missed);
  fdds::Topic* dds_topic = impl_->core->topic(topic, type);
  fdds::Subscriber* subscriber = impl_->core->subscriber();
  fdds::DataReaderQos qos;
  if (subscriber->get_datareader_qos_from_profile(profile, qos) != ReturnCode::RETCODE_OK) {
    throw std::runtime_error("twr::comm: data_reader profile '" + profile + "' not found in '" +
                             profiles_path().string() + "' (topic '" + topic + "')");
  }
  if (options.deadline) qos.deadline().period = to_duration(*options.deadline);
  // Data-sharing bypasses the transport: only the loopback transport may use it, so
  // that --transport names what carries the data (transport.hpp).
  if (!allows_data_sharing(impl_->core->transport())) qos.data_sharing().off();

  fdds::StatusMask mask = fdds::StatusMask::none();
  if (impl_->on_data) {
    impl_->type = make_type_support(type);
    impl_->scratch = impl_->type.create_data();
    mask << fdds::StatusMask::data_available();
  }
  if (impl_->on_deadline_missed) mask << fdds::StatusMask::requested_deadline_missed();
  mask << fdds::StatusMask::subscription_matched();
  impl_->reader = subscriber->create_datareader(dds_topic, qos, impl_.get(), mask);
  if (impl_->reader == nullptr) {
    throw std::runtime_error("twr::comm: create_datareader failed for topic '" + topic +
                             "' with profile '" + profile + "'");
  }
}

ReaderBase::~ReaderBase() {
  if (impl_ && impl_->reader != nullptr) {
    impl_->reader->set_listener(nullptr);
    impl_->core->subscriber()->delete_datareader(impl_->reader);
  }
}

ReaderBase::ReaderBase(ReaderBase&&) noexcept = default;
ReaderBase& ReaderBase::operator=(ReaderBase&&) noexcept = default;

bool ReaderBase::take_erased(void* sample) noexcept {
  fdds::SampleInfo info;
  while (impl_->reader->take_next_sample(sample, &info) == ReturnCode::RETCODE_OK) {
    if (info.valid_data) return true;
  }
  return false;
}

int ReaderBase::matched() const noexcept {
  // From the listener, never get_subscription_matched_status() (MatchedSet says why).
  return impl_->matched.count();
}

std::vector<std::string> ReaderBase::matched_participants() const { return impl_->matched.participants(); }

bool ReaderBase::wait_for_matched(int n, std::chrono::milliseconds timeout) const {
  return poll_until([&] { return matched() >= n; }, timeout);
}

const std::string& ReaderBase::topic() const noexcept { return impl_->topic; }

}  // namespace twr::comm::detail
