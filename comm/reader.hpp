// reader.hpp: a typed DataReader on one topic, created from a named QoS profile.
//
//   twr::comm::Reader<twr::RobotState> r(participant, state_topic(3), kStateProfile,
//       {.deadline = 3 * period, .on_deadline_missed = [](std::uint32_t n) { ... }},
//       [](const twr::RobotState& s) { ... });   // on the DDS listener thread
//
// Without an on_data callback, samples wait in the reader (keep-last per profile)
// for take(). With one, every valid sample is taken and handed to it on Fast DDS's
// listener thread as it arrives; the callback must not block for long.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "comm/participant.hpp"
#include "comm/types.hpp"

namespace twr::comm {

struct ReaderOptions {
  // Requested deadline: a sample is expected at least this often [ns]. Unset keeps
  // the profile's (infinite). Must not be shorter than the writer's offered one, or
  // they do not match.
  std::optional<std::chrono::nanoseconds> deadline{};
  // Called on the listener thread each time the deadline passes without a sample;
  // the argument is the total number of misses so far.
  std::function<void(std::uint32_t total_count)> on_deadline_missed{};
};

/// Who wrote a sample: its writer's GUID, hashed to 64 bits (FNV-1a), the same for every
/// sample of one DataWriter and another for a new one (a restarted process).
struct SampleOrigin {
  std::uint64_t writer = 0;
  /// The writer's participant: its GUID prefix hashed to 64 bits (FNV-1a), the same for
  /// every writer of one participant (a robot believes the states of the world's).
  std::uint64_t participant = 0;
};

namespace detail {
class ReaderBase {
 public:
  using ErasedCallback = std::function<void(const void* sample, const SampleOrigin& origin)>;
  // Throws std::runtime_error naming the topic/profile if anything cannot be created.
  ReaderBase(const Participant& participant, TypeId type, const std::string& topic,
             const std::string& profile, ReaderOptions options, ErasedCallback on_data);
  ~ReaderBase();
  ReaderBase(ReaderBase&&) noexcept;
  ReaderBase& operator=(ReaderBase&&) noexcept;

  int matched() const noexcept;
  // The participants (GUID prefixes in hex) of the matched writers.
  std::vector<std::string> matched_participants() const;
  // Waits (polling, 5 ms) until at least n writers are matched; false on timeout.
  bool wait_for_matched(int n, std::chrono::milliseconds timeout) const;
  const std::string& topic() const noexcept;

 protected:
  bool take_erased(void* sample) noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};
}  // namespace detail

template <TopicType T>
class Reader : private detail::ReaderBase {
 public:
  using DataCallback = std::function<void(const T&)>;
  using DataFromCallback = std::function<void(const T&, const SampleOrigin&)>;

  Reader(const Participant& participant, const std::string& topic, const std::string& profile,
         ReaderOptions options = {}, DataCallback on_data = {})
      : ReaderBase(participant, TopicTypeOf<T>::kId, topic, profile, std::move(options),
                   wrap(std::move(on_data))) {}
  // The same, handing each sample over with its origin.
  Reader(const Participant& participant, const std::string& topic, const std::string& profile,
         ReaderOptions options, DataFromCallback on_data)
      : ReaderBase(participant, TopicTypeOf<T>::kId, topic, profile, std::move(options),
                   wrap_from(std::move(on_data))) {}

  // Non-blocking: moves the oldest unread valid sample into `out` and returns true,
  // or returns false if there is none. Never throws.
  bool take(T& out) noexcept { return take_erased(&out); }

  using ReaderBase::matched;
  using ReaderBase::matched_participants;
  using ReaderBase::topic;
  using ReaderBase::wait_for_matched;

 private:
  static ErasedCallback wrap(DataCallback cb) {
    if (!cb) return {};
    return [cb = std::move(cb)](const void* sample, const SampleOrigin&) {
      cb(*static_cast<const T*>(sample));
    };
  }
  static ErasedCallback wrap_from(DataFromCallback cb) {
    if (!cb) return {};
    return [cb = std::move(cb)](const void* sample, const SampleOrigin& origin) {
      cb(*static_cast<const T*>(sample), origin);
    };
  }
};

}  // namespace twr::comm
