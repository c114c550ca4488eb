#pragma once
// The monitor's DDS side: it reads every topic of the convoy and writes none. Readers
// for a robot's state, command and status are created (on the main thread) once the
// robot appears in the roster. States and commands pass guard:: checks first; the
// model counts what they drop (bad_samples) and never shows it. With state_batch, one
// reader of twr/world/states (twr-sim --state-batch) takes every robot's state instead:
// each entry is checked as a sample of its robot's state topic, and an entry of a robot
// the roster does not list is dropped (wrong id).

#include <atomic>
#include <cstdio>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "comm/participant.hpp"
#include "protocol/world_source.hpp"
#include "comm/reader.hpp"
#include "guard/sample_guard.hpp"
#include "monitor/model.hpp"
#include "recording/recorder.hpp"

namespace twr::monitor {

/// Every state and command with its receive stamp, as CSV (thread-safe). Rows reach the
/// file at least every kFlushNs of receive time (a monitor killed loses at most that);
/// rows offered after close() are not written.
class SampleLog {
 public:
  /// Columns of the file.
  static constexpr const char* kHeader =
      "kind,robot,seq,answers_seq,sim_time,stamp_ns,answers_stamp_ns,recv_ns,x,y,psi,u,r,x_e,y_e,"
      "psi_e";
  /// Opens `path` for writing; throws std::runtime_error naming it.
  explicit SampleLog(const std::string& path);
  static constexpr std::int64_t kFlushNs = 100'000'000;
  void state(const twr::RobotState& s, std::int64_t recv_ns);
  void command(const twr::VelocityCommand& c, std::int64_t recv_ns);
  /// Flushes and closes; throws std::runtime_error if writing failed.
  void close();

 private:
  void flush_if_due_locked(std::int64_t recv_ns);
  std::mutex mutex_;
  std::string path_;
  std::optional<std::int64_t> flushed_ns_;  // receive time of the last flush
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file_{nullptr, &std::fclose};
};

class Link {
 public:
  /// Throws std::runtime_error naming what failed.
  /// `recorder`, when set, gets every sample of every topic as received (before the
  /// guard's checks), serialized again by its type support (comm/cdr.hpp).
  Link(int domain, const comm::Transport& transport, Model& model, SampleLog* log,
       recording::Recorder* recorder = nullptr, bool state_batch = false);
  ~Link();
  /// Creates the readers of robots that joined the roster and removes those of ids it no
  /// longer names; believes a restarted world once the world has been silent. Call from
  /// the main thread.
  void sync();
  /// Stops every reader: no callback runs once it returns (call before the model or the
  /// log is closed). Idempotent.
  void stop();

 private:
  Model& model_;
  SampleLog* log_;
  recording::Recorder* recorder_;
  comm::Participant participant_;
  // A reader's checks, started over when a new world run (roster epoch) begins.
  template <class Guard>
  struct RunGuard {
    Guard guard;
    std::uint64_t epoch = 0;
    guard::Verdict check(const auto& sample, std::uint64_t run_epoch, std::int64_t now_ns) {
      if (epoch != run_epoch) {
        epoch = run_epoch;
        guard.reset();
      }
      return guard.check(sample, now_ns);
    }
  };
  std::atomic<std::uint64_t> epoch_{0};  // the newest roster's
  // Whose states, rosters and world status are believed (protocol::WorldSource: the
  // world's participant), used from every listener thread and sync(), under its mutex;
  // the newest roster of another participant is kept for a takeover by a restarted world.
  std::mutex source_mutex_;
  protocol::WorldSource source_{kTakeoverNs};
  std::optional<twr::Roster> kept_roster_;
  static constexpr std::int64_t kTakeoverNs = 500'000'000;  // as a robot's stale_after_s
  // The verdict on a state or batch of `participant`, counted as a foreign writer's drop
  // on robot `id` when it is not the world's; false: not to be used.
  bool believed(std::uint64_t participant, std::uint32_t id, std::int64_t now_ns);
  void on_roster(const twr::Roster& r, std::uint64_t participant);
  void apply_roster(const twr::Roster& r);
  // One robot's checks and readers (the readers last: destroyed first, so no callback
  // outlives the guard it uses).
  struct RobotEndpoints {
    std::unique_ptr<RunGuard<guard::StateGuard>> state_guard;
    std::unique_ptr<RunGuard<guard::CommandGuard>> command_guard;
    std::unique_ptr<comm::Reader<twr::RobotState>> state;  // none with batched states
    std::unique_ptr<comm::Reader<twr::VelocityCommand>> command;
    std::unique_ptr<comm::Reader<twr::TrackerStatus>> status;
  };
  std::unique_ptr<comm::Reader<twr::Roster>> roster_;
  std::unique_ptr<comm::Reader<twr::WorldStatus>> world_;
  void on_batch(const twr::StateBatch& b, const comm::SampleOrigin& from);  // its listener only
  bool state_batch_;
  std::map<std::uint32_t, RunGuard<guard::StateGuard>> batch_guards_;  // on_batch only
  std::vector<std::uint32_t> batch_roster_;  // on_batch only: the roster's ids, capacity kept
  std::unique_ptr<comm::Reader<twr::StateBatch>> batch_;
  std::map<std::uint32_t, RobotEndpoints> robots_;  // the newest roster's ids (sync())
};

}  // namespace twr::monitor
