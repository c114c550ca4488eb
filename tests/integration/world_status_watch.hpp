#pragma once
// What the world counted, as it publishes it: a reader of twr/world/status (twr::WorldStatus:
// per robot its dropped commands, over every robot the drops by reason) in the test process,
// on this test's DDS domain. Tests synchronise on these samples instead of reading numbers
// out of the world's log. Create it before the world starts; the topic is transient-local
// (keep-last 1), so a watch made later still gets the latest status.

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

class WorldStatusWatch {
 public:
  /// `transport` as the world's (a DDS Security bundle in it, e.g. the "monitor" identity,
  /// for a secure world).
  explicit WorldStatusWatch(comm::Transport transport = {})
      : participant_(std::stoi(test_domain()), "twr-test-world-status", std::move(transport)),
        reader_(participant_, comm::world_status_topic(), comm::kStatusProfile, {},
                [this](const twr::WorldStatus& s) {
                  {
                    std::lock_guard lock(mutex_);
                    latest_ = s;
                    ++received_;
                  }
                  cv_.notify_all();
                }) {}
  WorldStatusWatch(const WorldStatusWatch&) = delete;
  WorldStatusWatch& operator=(const WorldStatusWatch&) = delete;

  /// Waits (bounded by `timeout`) until the latest status satisfies `done`, and returns it;
  /// nullopt on timeout.
  std::optional<twr::WorldStatus> wait_for(const std::function<bool(const twr::WorldStatus&)>& done,
                                           std::chrono::milliseconds timeout) {
    std::unique_lock lock(mutex_);
    if (!cv_.wait_for(lock, timeout, [&] { return latest_ && done(*latest_); })) return {};
    return latest_;
  }
  /// Waits until the world's status reaches step `seq` (its final status is written with
  /// the final step once the run has ended, with the final drop counts).
  std::optional<twr::WorldStatus> wait_for_step(std::uint64_t seq,
                                                std::chrono::milliseconds timeout) {
    return wait_for([seq](const twr::WorldStatus& s) { return s.seq() >= seq; }, timeout);
  }
  /// The latest status (nullopt before the first).
  std::optional<twr::WorldStatus> latest() {
    std::lock_guard lock(mutex_);
    return latest_;
  }
  std::uint64_t received() {
    std::lock_guard lock(mutex_);
    return received_;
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
    static const char* const kNames[6] = {"non-finite",   "out of limits", "wrong id",
                                          "seq repeated", "seq backwards", "future stamp"};
    std::string out = "total " + std::to_string(d.total()) + " (";
    for (std::size_t i = 0; i < 6; ++i) {
      out += (i ? ", " : "") + std::string(kNames[i]) + " " + std::to_string(d.by_reason()[i]);
    }
    return out + ")" + (d.total() ? ", last: " + std::string(d.last_detail()) : std::string());
  }

 private:
  comm::Participant participant_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::optional<twr::WorldStatus> latest_;
  std::uint64_t received_ = 0;
  comm::Reader<twr::WorldStatus> reader_;  // last: its callback uses the members above
};

}  // namespace twr::test
