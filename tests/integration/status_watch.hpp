#pragma once
// What the convoy's processes say on their status topics, read in the test process on this
// test's DDS domain: tests synchronise on these samples instead of reading numbers or
// states out of a child's log. TopicWatch<T> keeps the latest sample of one topic;
// WorldStatusWatch reads twr/world/status (twr::WorldStatus: per robot its dropped
// commands, over every robot the drops by reason), RobotStatusWatch twr/<id>/status
// (twr::TrackerStatus: the robot's health and why). Create a watch before the process it
// watches starts; the status topics are transient-local (keep-last 1), so a watch made
// later still gets the latest sample.

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <string>

#include "comm/participant.hpp"
#include "comm/reader.hpp"
#include "comm/topics.hpp"
#include "process_group.hpp"

namespace twr::test {

template <comm::TopicType T>
class TopicWatch {
 public:
  /// `transport` as the watched process's (a DDS Security bundle in it, e.g. the
  /// "monitor" identity, for a secure convoy).
  TopicWatch(const std::string& topic, comm::Transport transport)
      : participant_(std::stoi(test_domain()), "twr-test-watch", std::move(transport)),
        reader_(participant_, topic, comm::kStatusProfile, {}, [this](const T& s) {
          {
            std::lock_guard lock(mutex_);
            latest_ = s;
            ++received_;
          }
          cv_.notify_all();
        }) {}
  TopicWatch(const TopicWatch&) = delete;
  TopicWatch& operator=(const TopicWatch&) = delete;

  /// Waits (bounded by `timeout`) until the latest sample satisfies `done`, and returns
  /// it; nullopt on timeout.
  std::optional<T> wait_for(const std::function<bool(const T&)>& done,
                            std::chrono::milliseconds timeout) {
    std::unique_lock lock(mutex_);
    if (!cv_.wait_for(lock, timeout, [&] { return latest_ && done(*latest_); })) return {};
    return latest_;
  }
  /// The latest sample (nullopt before the first).
  std::optional<T> latest() {
    std::lock_guard lock(mutex_);
    return latest_;
  }
  std::uint64_t received() {
    std::lock_guard lock(mutex_);
    return received_;
  }

 private:
  comm::Participant participant_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::optional<T> latest_;
  std::uint64_t received_ = 0;
  comm::Reader<T> reader_;  // last: its callback uses the members above
};

class WorldStatusWatch : public TopicWatch<twr::WorldStatus> {
 public:
  explicit WorldStatusWatch(comm::Transport transport = {})
      : TopicWatch(comm::world_status_topic(), std::move(transport)) {}

  /// Waits until the world's status reaches step `seq` (its final status is written with
  /// the final step once the run has ended, with the final drop counts).
  std::optional<twr::WorldStatus> wait_for_step(std::uint64_t seq,
                                                std::chrono::milliseconds timeout) {
    return wait_for([seq](const twr::WorldStatus& s) { return s.seq() >= seq; }, timeout);
  }

  /// Robot `id`'s dropped commands in `s` (nullopt if `s` lists no such robot).
  static std::optional<std::uint64_t> robot_drops(const twr::WorldStatus& s, std::uint32_t id) {
    for (const twr::RobotLink& r : s.robots()) {
      if (r.id() == id) return r.cmd_drops();
    }
    return std::nullopt;
  }
  /// "total 12 (non-finite 0, out of limits 12, ...), last: <detail>", for messages.
  static std::string drops_text(const twr::SampleDrops& d) {
    static const char* const kNames[7] = {"non-finite",   "out of limits", "wrong id",
                                          "seq repeated", "seq backwards", "future stamp",
                                          "foreign writer"};
    std::string out = "total " + std::to_string(d.total()) + " (";
    for (std::size_t i = 0; i < 7; ++i) {
      out += (i ? ", " : "") + std::string(kNames[i]) + " " + std::to_string(d.by_reason()[i]);
    }
    return out + ")" + (d.total() ? ", last: " + std::string(d.last_detail()) : std::string());
  }
};

class RobotStatusWatch : public TopicWatch<twr::TrackerStatus> {
 public:
  explicit RobotStatusWatch(std::uint32_t id, comm::Transport transport = {})
      : TopicWatch(comm::status_topic(id), std::move(transport)) {}

  /// Waits until the robot's status has `health` and a detail that begins with `detail`.
  std::optional<twr::TrackerStatus> wait_for_health(twr::Health health, const std::string& detail,
                                                    std::chrono::milliseconds timeout) {
    return wait_for(
        [&](const twr::TrackerStatus& s) {
          return s.health() == health && std::string(s.detail()).rfind(detail, 0) == 0;
        },
        timeout);
  }
};

}  // namespace twr::test
