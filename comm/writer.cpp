#include "comm/writer.hpp"

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <stdexcept>

#include "comm/endpoint_util.hpp"
#include "comm/participant_core.hpp"
#include "comm/profiles.hpp"

namespace twr::comm::detail {

struct WriterBase::Impl : public fdds::DataWriterListener {
  std::shared_ptr<ParticipantCore> core;
  fdds::DataWriter* writer = nullptr;
  std::string topic;
  MatchedSet matched;  // the matched readers

  void on_publication_matched(fdds::DataWriter* /*w*/, const fdds::PublicationMatchedStatus& status) override {
    matched.update(status.last_subscription_handle, status.current_count_change, status.current_count);
  }
};

WriterBase::WriterBase(const Participant& participant, TypeId type, const std::string& topic,
                       const std::string& profile, const WriterOptions& options)
    : impl_(std::make_unique<Impl>()) {
  impl_->core = participant.core();
  impl_->topic = topic;
  fdds::Topic* dds_topic = impl_->core->topic(topic, type);
  fdds::Publisher* publisher = impl_->core->publisher();
  fdds::DataWriterQos qos;
  if (publisher->get_datawriter_qos_from_profile(profile, qos) != ReturnCode::RETCODE_OK) {
    throw std::runtime_error("twr::comm: data_writer profile '" + profile + "' not found in '" +
                             profiles_path().string() + "' (topic '" + topic + "')");
  }
  if (options.deadline) qos.deadline().period = to_duration(*options.deadline);
  // Data-sharing bypasses the transport: only the loopback transport may use it, so
  // that --transport names what carries the data (transport.hpp).
  if (!allows_data_sharing(impl_->core->transport())) qos.data_sharing().off();
  impl_->writer = publisher->create_datawriter(dds_topic, qos, impl_.get(),
                                                fdds::StatusMask::publication_matched());
  if (impl_->writer == nullptr) {
    throw std::runtime_error("twr::comm: create_datawriter failed for topic '" + topic +
                             "' with profile '" + profile + "'");
  }
}

WriterBase::~WriterBase() {
  if (impl_ && impl_->writer != nullptr) {
    impl_->writer->set_listener(nullptr);
    impl_->core->publisher()->delete_datawriter(impl_->writer);
  }
}

WriterBase::WriterBase(WriterBase&&) noexcept = default;
WriterBase& WriterBase::operator=(WriterBase&&) noexcept = default;

bool WriterBase::write_erased(const void* sample) noexcept {
  // DataWriter::write takes a non-const pointer but only serializes the sample.
  return impl_->writer->write(const_cast<void*>(sample));
}

int WriterBase::matched() const noexcept {
  // From the listener, never get_publication_matched_status(): reading the status zeroes
  // the change a concurrent callback reports (comm/endpoint_util.hpp, MatchedSet).
  return impl_->matched.count();
}

std::vector<std::string> WriterBase::matched_participants() const { return impl_->matched.participants(); }

bool WriterBase::wait_for_matched(int n, std::chrono::milliseconds timeout) const {
  return poll_until([&] { return matched() >= n; }, timeout);
}

bool WriterBase::wait_for_acknowledgments(std::chrono::milliseconds timeout) const {
  return impl_->writer->wait_for_acknowledgments(to_duration(timeout)) == ReturnCode::RETCODE_OK;
}

const std::string& WriterBase::topic() const noexcept { return impl_->topic; }

}  // namespace twr::comm::detail
