// writer.hpp: a typed DataWriter on one topic, created from a named QoS profile.
//
//   twr::comm::Writer<twr::RobotState> w(participant, state_topic(3), kStateProfile,
//                                        {.deadline = 3 * period});
//   w.write(state);
//
// T is one of the twr IDL types (comm/types.hpp). Fast DDS stays behind detail::.
#pragma once

#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "comm/participant.hpp"
#include "comm/types.hpp"

namespace twr::comm {

struct WriterOptions {
  // Offered deadline: the writer promises a sample at least this often [ns]. Unset
  // keeps the profile's (infinite). Follows from the run-time rate.
  std::optional<std::chrono::nanoseconds> deadline{};
};

namespace detail {
class WriterBase {
 public:
  // Throws std::runtime_error naming the topic/profile if anything cannot be created.
  WriterBase(const Participant& participant, TypeId type, const std::string& topic,
             const std::string& profile, const WriterOptions& options);
  ~WriterBase();
  WriterBase(WriterBase&&) noexcept;
  WriterBase& operator=(WriterBase&&) noexcept;

  // Number of matched readers. Never throws.
  int matched() const noexcept;
  // The participants (GUID prefixes in hex) of the matched readers.
  std::vector<std::string> matched_participants() const;
  // Waits (polling, 5 ms) until at least n readers are matched; false on timeout.
  bool wait_for_matched(int n, std::chrono::milliseconds timeout) const;
  // Reliable profiles: waits until every matched reader acknowledged every sample
  // written so far; false on timeout. Best-effort: returns true at once.
  bool wait_for_acknowledgments(std::chrono::milliseconds timeout) const;
  const std::string& topic() const noexcept;

 protected:
  bool write_erased(const void* sample) noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};
}  // namespace detail

template <TopicType T>
class Writer : private detail::WriterBase {
 public:
  Writer(const Participant& participant, const std::string& topic, const std::string& profile,
         const WriterOptions& options = {})
      : WriterBase(participant, TopicTypeOf<T>::kId, topic, profile, options) {}

  // Publishes one sample. Per-tick safe: never throws; false if Fast DDS refused it
  // (e.g. a reliable writer blocked past max_blocking_time).
  bool write(const T& sample) noexcept { return write_erased(&sample); }

  using WriterBase::matched;
  using WriterBase::matched_participants;
  using WriterBase::topic;
  using WriterBase::wait_for_acknowledgments;
  using WriterBase::wait_for_matched;
};

}  // namespace twr::comm
