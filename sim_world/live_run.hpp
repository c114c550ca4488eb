#pragma once
// One live world run: the WorldLoop (protocol/world_loop.hpp) fed with the commands the
// WorldLink receives and with the clock, and its actions carried out on the World
// (physics), the WorldLink (DDS, recording) and the summary. Shared by the lockstep and
// the real-time world; the loops around it (live_world.cpp, realtime_world.cpp) only
// wait and tick.

#include <twr.h>

#include <array>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "core/latency.hpp"
#include "protocol/world_loop.hpp"
#include "sim_world/live_world.hpp"
#include "sim_world/world_link.hpp"

namespace twr::sim {

class LiveRun {
 public:
  /// Throws std::invalid_argument / std::runtime_error naming what is wrong.
  LiveRun(const LiveConfig& config, bool lockstep);
  ~LiveRun();

  /// The roster (RUN_STARTING), discovery, the roster (RUN_ACTIVE). False when stopped
  /// before every endpoint matched.
  bool discover();
  /// State 0 goes out; the clock starts.
  void start();
  /// Main thread: the loop's tick at CLOCK_MONOTONIC now, or its stop when
  /// LiveConfig::stop_requested says so. Prints the progress line when due.
  void tick();
  /// Lockstep: waits up to `period` for the run to end. False once it has.
  bool wait(std::chrono::nanoseconds period);
  bool ended();
  /// Real time: when the next step is due [CLOCK_MONOTONIC ns].
  std::int64_t next_deadline();
  bool stop_requested() const { return c_.stop_requested && c_.stop_requested(); }
  /// The final status and roster; waits for them to be acknowledged (bounded). Throws
  /// std::runtime_error with the reason when the run was aborted.
  LiveSummary finish();

 private:
  void on_command(std::size_t i, const twr::VelocityCommand& cmd, std::uint64_t writer,
                  std::int64_t now);
  void execute_locked(const std::vector<protocol::Action>& actions, std::int64_t now);
  void publish_status_locked(std::int64_t now);
  void record_locked();
  void progress_locked(std::int64_t now);

  LiveConfig c_;
  bool lockstep_;
  World world_;
  protocol::WorldLoop loop_;
  std::mutex mutex_;
  std::condition_variable cv_;
  bool ended_ = false;
  protocol::EndCode end_code_ = protocol::EndCode::kFinished;
  std::string end_why_;
  std::uint64_t last_recorded_ = 0;
  std::size_t max_writers_ = 1;
  std::int64_t t0_ = 0, next_progress_ = 0;
  std::vector<std::optional<core::Velocity>> applied_;
  std::vector<std::optional<core::PostureError>> errors_;
  std::vector<BodyState> present_;  // the robots still in the world, for the collision check
  twr::WorldStatus status_;
  core::LatencyHistogram loop_hist_;  // state stamp -> command received [us]
  core::LatencyHistogram cmd_hop_;    // command stamp -> command received [us]
  // The step's first state write -> command received [us]: the same start for every robot,
  // per-robot topics or one batch (the loop's start is each robot's own state stamp).
  core::LatencyHistogram step_hist_;
  // When the last kStepRing steps' states were written: {k, just before the first write}.
  static constexpr std::size_t kStepRing = 64;
  std::array<std::pair<std::uint64_t, std::int64_t>, kStepRing> step_written_{};
  Proximity proximity_;
  std::unique_ptr<WorldLink> link_;  // last: its readers call on_command
};

}  // namespace twr::sim
