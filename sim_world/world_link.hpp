#pragma once
// The live world's DDS side, shared by the lockstep and real-time loops: the roster, one
// state writer per robot (with LiveConfig::state_batch, one batch writer for all too; the
// per-robot topics are then written only while a tool reads them) and one command reader
// per robot, the world status, the discovery gate and
// the recording.

#include <cstdint>
#include <cstdio>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "comm/participant.hpp"
#include "comm/reader.hpp"
#include "comm/writer.hpp"
#include "core/impairment.hpp"
#include "guard/sample_guard.hpp"
#include "sim_world/live_world.hpp"

namespace twr::sim {

class WorldLink {
 public:
  /// Called on the DDS listener thread for each command of robot index i that passed the
  /// field checks, with its writer's key and its CLOCK_MONOTONIC receive time [ns]. The
  /// seq and answer rules are the WorldLoop's (protocol/world_loop.hpp).
  using CommandSink =
      std::function<void(std::size_t i, const twr::VelocityCommand&, std::uint64_t writer, std::int64_t)>;

  /// Creates every endpoint and opens the recording. Throws std::runtime_error naming
  /// what failed.
  WorldLink(const LiveConfig& config, bool lockstep, CommandSink sink);
  bool stop_requested() const { return config_.stop_requested && config_.stop_requested(); }
  ~WorldLink();

  /// Publishes the roster in `state`, with `detail` (truncated to the IDL bound).
  void publish_roster(twr::RunState state, const std::string& detail);
  /// Blocks until every robot's endpoints have matched, per robot: one participant writes
  /// its cmd topic and reads its state topic (a follower's also its target's), and every
  /// state topic has its readers (1 + followers + monitors); with state_batch: one
  /// participant writes its cmd topic and reads twr/world/states, which has 1 reader per
  /// robot + monitors. Returns false once
  /// LiveConfig::stop_requested says so; throws std::runtime_error naming the missing
  /// endpoints on timeout.
  bool wait_for_discovery();
  /// Writers matched on robot index i's cmd topic.
  int cmd_writers(std::size_t i) const { return commands_[i].matched(); }
  /// Counts a command of robot index i dropped by the world's rules (in the status).
  void count_rule_drop(std::size_t i, twr::DropReason reason, std::uint64_t seq);
  const std::string& cmd_topic(std::size_t i) const { return commands_[i].topic(); }
  /// Publishes every robot's state at step k (with the configured noise, if any).
  void publish_states(const World& world, std::uint64_t k);
  /// Publishes the last step's states again, unchanged (same noise, new stamps).
  void republish_states();
  /// Publishes `status` with the command drops filled in (cmd_drops, robots[i].cmd_drops;
  /// robots[i].id set when robots is empty).
  void publish_world_status(twr::WorldStatus& status);
  /// Commands dropped so far, over every robot.
  std::uint64_t command_drops() const;
  /// Appends the rows of step k; `extra(i)` gives robot i's extra columns (real-time).
  /// The rows reach the file at least every kRecordFlushNs of wall time. Every write is
  /// checked (ferror after each step's rows, each fflush): the first that fails is said on
  /// stderr at once with its errno, the file is cut back to its last complete flush (whole
  /// rows only) and the run goes on unrecorded.
  void record(const World& world, const std::vector<std::optional<core::PostureError>>& errors,
              const std::function<std::string(std::size_t)>& extra = {});
  /// Waits (bounded) until the final roster has reached every robot; flushes and closes
  /// the record. Returns what the record lost ("--record: writing 'F' failed at t = ...");
  /// empty when every row was written.
  std::string finish();

  /// Robot index i leaves the world (real time, its commands stopped for
  /// LiveConfig::remove_after_s): its state is no longer published or recorded, and the
  /// roster (same epoch: the same run) lists it no more, with the robots that tracked it
  /// tracking its target instead. Publishes the roster in `state`.
  void remove_robot(std::size_t i, twr::RunState state);
  bool removed(std::size_t i) const noexcept { return removed_[i] != 0; }

  std::size_t size() const noexcept { return config_.robots.size(); }
  std::string robot_label(std::size_t i) const;
  // The participants discovered, their endpoints and each topic's matches (for errors).
  std::string discovery_report() const;

 private:
  void write_batch();  // last_batch_, stamped now
  void flush_record(double t);           // fflush and ferror, checked; t: the last row's time
  void fail_record(double t, int error);  // reports, stops the record, cuts it to whole rows

  LiveConfig config_;
  bool lockstep_;
  std::vector<int> state_readers_;  // expected readers per state topic
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> record_{nullptr, &std::fclose};
  static constexpr std::int64_t kRecordFlushNs = 100'000'000;
  std::int64_t record_flushed_ns_ = 0;  // CLOCK_MONOTONIC of the last flush
  std::uintmax_t record_good_bytes_ = 0;  // the file's size at its last complete flush
  double record_good_t_ = -1.0;           // the time of its last row then; < 0: no row
  double record_last_t_ = -1.0;           // the time of the last row written
  std::string record_error_;              // the first failed write; empty: none
  core::NormalDeviates noise_;  // the published states' noise (SplitMix64, Marsaglia polar)
  std::uint64_t epoch_;         // this world's run, in the roster
  comm::Participant participant_;
  comm::Writer<twr::Roster> roster_;
  comm::Writer<twr::WorldStatus> status_;
  std::vector<comm::Writer<twr::RobotState>> states_;
  std::vector<twr::RobotState> last_states_;  // as published, for republish_states()
  std::optional<comm::Writer<twr::StateBatch>> batch_;  // state_batch: beside states_
  twr::StateBatch last_batch_;                          // as published, for republish_states()
  std::vector<char> removed_;                 // robots that left (remove_robot)
  mutable std::mutex guards_mutex_;
  std::vector<guard::CommandGuard> guards_;  // per robot index; guards_mutex_
  std::size_t last_dropped_ = 0;             // index of the robot with the newest drop
  std::vector<comm::Reader<twr::VelocityCommand>> commands_;  // last: they call the sink
};

}  // namespace twr::sim
