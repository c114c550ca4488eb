// endpoint_util.hpp: internal helpers shared by writer.cpp and reader.cpp.
#pragma once

#include <fastdds/rtps/common/InstanceHandle.h>
#include <fastdds/rtps/common/Time_t.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace twr::comm::detail {

// A std::chrono duration as a Fast DDS Duration_t (saturating at ~68 years).
inline eprosima::fastrtps::Duration_t to_duration(std::chrono::nanoseconds ns) {
  const auto sec = std::chrono::duration_cast<std::chrono::seconds>(ns);
  const auto rest = ns - sec;
  return eprosima::fastrtps::Duration_t(static_cast<std::int32_t>(sec.count()),
                                        static_cast<std::uint32_t>(rest.count()));
}

// The matched remote endpoints of one local endpoint, kept from its listener's matched
// callbacks (Fast DDS 2.9 has no get_matched_publications/subscriptions).
//
// Fast DDS 2.9 hands the listener its accumulated status and zeroes the *_change fields
// after the callback; get_publication/subscription_matched_status() zeroes them too. A
// poll of that status between a match and its callback (the world polled its writers'
// counts every 10 ms while discovery ran) left the callback with current_count_change 0:
// the match was counted but its endpoint never entered the set, and the world waited for
// a participant it had matched. So the count comes from the callbacks alone (current_count,
// absolute), nothing else reads the status, and a callback whose change was taken still
// adds its endpoint while the set holds fewer than current_count.
class MatchedSet {
 public:
  void update(const eprosima::fastrtps::rtps::InstanceHandle_t& handle, int change, int current_count) {
    const auto guid = eprosima::fastrtps::rtps::iHandle2GUID(handle);
    std::lock_guard lock(mutex_);
    const auto it = std::find(guids_.begin(), guids_.end(), guid);
    if (change < 0) {
      if (it != guids_.end()) guids_.erase(it);
    } else if (it == guids_.end() &&
               (change > 0 || static_cast<int>(guids_.size()) < current_count)) {
      guids_.push_back(guid);
    }
    count_ = current_count;
  }
  // The matched count Fast DDS last reported (it may exceed the set's size only if two
  // matches were reported by one callback).
  int count() const {
    std::lock_guard lock(mutex_);
    return count_;
  }
  // Their participants: GUID prefixes in hex.
  std::vector<std::string> participants() const {
    std::lock_guard lock(mutex_);
    std::vector<std::string> out;
    for (const auto& g : guids_) out.push_back(prefix_hex(g.guidPrefix));
    return out;
  }
  static std::string prefix_hex(const eprosima::fastrtps::rtps::GuidPrefix_t& p) {
    static constexpr char kHex[] = "0123456789abcdef";
    std::string s;
    for (auto b : p.value) {
      s += kHex[(b >> 4) & 0xf];
      s += kHex[b & 0xf];
    }
    return s;
  }

 private:
  mutable std::mutex mutex_;
  std::vector<eprosima::fastrtps::rtps::GUID_t> guids_;
  int count_ = 0;
};

// A writer's GUID hashed to 64 bits (FNV-1a over its 16 bytes).
inline std::uint64_t guid_key(const eprosima::fastrtps::rtps::GUID_t& g) {
  std::uint64_t h = 1469598103934665603ull;
  const auto mix = [&h](std::uint8_t b) { h = (h ^ b) * 1099511628211ull; };
  for (auto b : g.guidPrefix.value) mix(b);
  for (auto b : g.entityId.value) mix(b);
  return h;
}

// A participant's GUID prefix hashed to 64 bits (FNV-1a over its 12 bytes): the same for
// every endpoint of one participant.
inline std::uint64_t prefix_key(const eprosima::fastrtps::rtps::GuidPrefix_t& p) {
  std::uint64_t h = 1469598103934665603ull;
  for (auto b : p.value) h = (h ^ b) * 1099511628211ull;
  return h;
}

// Polls `done` every 5 ms until it returns true or `timeout` passes.
template <class Predicate>
bool poll_until(Predicate done, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    if (std::chrono::steady_clock::now() >= end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

}  // namespace twr::comm::detail
