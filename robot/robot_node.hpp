#pragma once
// What the leader and follower processes share: one robot's DDS endpoints and when the
// controller runs.
//
// The node reads its own state (and, for a follower, its target's: every new target
// state goes to on_target first, in order). By default, when it holds both for the same
// world step k it calls the robot's control function once and writes the command
// answering k; a state k that arrives again (the lockstep world re-sends when an answer
// is missing) gets the same command again; older steps are ignored. This runs on the DDS
// listener thread (Executor::kListener) or on a thread of the node's own woken by the
// listener (kThread). With rate_hz > 0 a timer thread of the node's own runs the
// controller at that rate on the newest states instead (real-time worlds only).
//
// Every received state passes guard::StateGuard first: a dropped sample changes nothing
// (the robot keeps its last command) and is counted in the status. Until the first
// command the status says what the robot waits for ("waiting for the world", "waiting
// for target 2").
//
// One process per robot id: each node announces its claim (CLOCK_MONOTONIC start and
// pid) in its status and reads the other statuses of its id. The earliest claim keeps
// the id (the lower pid on a tie); a node that sees an earlier one exits (run() throws
// IdInUse). Commands are not held back meanwhile: of two started at once, both answer
// states until they have discovered each other's claim (the world takes the first
// answer of each step), then the later one leaves.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>

#include "comm/participant.hpp"
#include "comm/reader.hpp"
#include "comm/writer.hpp"
#include "core/latency.hpp"
#include "guard/sample_guard.hpp"

namespace twr::robot {

/// The robot's decision for one step: the command and, for a follower, its status fields.
struct Decision {
  twr::VelocityCommand command;  ///< u, r, mode, has_error, x_e, y_e, psi_e filled in
  double gap = 0.0;              ///< distance to the target [m]
  double spacing_l2 = 0.0;       ///< sqrt(sum x_e^2 dt) so far [m s^0.5]
  std::uint64_t inputs_dropped = 0, held_steps = 0;
  double input_age_s = 0.0;      ///< age of the own state acted on [s]
  std::uint64_t safety_binds = 0;  ///< steps the safety filter capped so far
  bool safety_bound = false;       ///< it capped this command
};

/// Where the controller runs when it answers every state.
enum class Executor {
  kListener,  ///< on the DDS listener thread, no hand-off
  kThread,    ///< on the node's own thread, woken by the listener
};

/// Another process holds this robot's id.
struct IdInUse : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

struct NodeConfig {
  std::string process_name;         ///< participant name, e.g. "twr-follower-3"
  int domain = 0;
  comm::Transport transport;
  std::uint32_t id = 0;
  std::optional<std::uint32_t> target;  ///< followers only
  std::string controller;           ///< for the status topic
  double start_timeout_s = 60.0;    ///< no state at all for this long: exit with an error [s]
  double silence_timeout_s = 5.0;   ///< states stop for this long after the first: error [s]
  Executor executor = Executor::kListener;
  double rate_hz = 0.0;             ///< > 0: run the controller at this rate [Hz]
  /// Fault injection: from this sim time on, write no command (the robot goes silent but
  /// keeps running) [s]. Infinity: never.
  double silent_after_s = std::numeric_limits<double>::infinity();
  /// Run the controller only once the roster has said which mode the world is in (the
  /// follower's input impairment acts in sim time in lockstep, on the wall clock otherwise).
  bool wait_for_roster = false;
  /// States stop for silence_timeout_s: exit with an error (kExit), or hold: after
  /// stale_after_s write a zero HOLD command now and then, say why in the status, and wait
  /// for a world (kHold).
  enum class WorldLost { kExit, kHold } world_lost = WorldLost::kHold;
  double stale_after_s = 0.5;
  /// A new world (a new roster epoch) after one was lost: go on with it, or stay stopped
  /// (zero HOLD commands) until SIGUSR1.
  bool resume_on_new_world = true;
  /// The target leaves the world (the roster lists it no more and gives this robot the
  /// target's target): track that one (true), or hold (false).
  bool retarget_on_lost = false;
};

/// A new run of the world began (a new roster epoch after the first), or the robot
/// re-targeted: what it keeps of its target (a follower's history) must go.
using NewRunFn = std::function<void()>;

/// When a control call happens: the world's mode (from its roster; real time until the
/// roster is in) and CLOCK_MONOTONIC now.
struct StepClock {
  bool lockstep = false;
  std::int64_t now_ns = 0;
};

/// Own state, the target's state (followers; null for the leader) -> decision.
/// Called at most once per world step, on the listener thread. Must not throw.
using ControlFn = std::function<Decision(const twr::RobotState& own, const twr::RobotState* target,
                                         const StepClock& clock)>;
/// Each new state (own: true for the robot's own, false for its target's), in seq order per
/// topic, with the CLOCK_MONOTONIC time it was received, before any control call.
using InputFn = std::function<void(bool own, const twr::RobotState& state, const StepClock& received)>;

class RobotNode {
 public:
  /// Creates the participant and endpoints; throws std::runtime_error naming what failed.
  RobotNode(const NodeConfig& config, ControlFn control, InputFn on_input = {}, NewRunFn on_new_run = {});
  ~RobotNode();

  /// Blocks until the world reports the run finished (returns 0) or aborted (returns 2),
  /// SIGINT/SIGTERM (returns 128 + signal), or a timeout (throws std::runtime_error
  /// naming it). Checks the roster's target for this robot against the configured one.
  int run();

 private:
  void on_state(bool own, const twr::RobotState& state);
  void on_roster(const twr::Roster& roster);
  // With mutex_ held: answer the paired step if it is new, re-send if asked to.
  void answer_locked(bool resend);
  // With mutex_ held: run the controller on own_ (and target_) and write the command.
  void compute_locked();
  void publish_status(const twr::RobotState& own, const Decision& d);
  // With mutex_ held: id, target, controller, loop statistics, drops and claim.
  void fill_status_locked(twr::TrackerStatus& s) const;
  // With mutex_ held: before the first command, what the node waits for; after it, the
  // last status again when the drop count changed.
  void refresh_status_locked();
  void on_claim(const twr::TrackerStatus& other);
  std::string claim_lost() const;
  void worker_loop();
  void timer_loop();

  NodeConfig config_;
  ControlFn control_;
  InputFn on_input_;
  NewRunFn on_new_run_;
  // World lost and found again: holding (no world), stopped (a new world, told to stay).
  bool holding_ = false, stopped_ = false;
  unsigned resume_seen_ = 0;
  std::chrono::steady_clock::time_point last_hold_write_;
  void hold_locked(const std::string& why);
  // With mutex_ held (released while the reader is made): track `target` from now on.
  void retarget_locked(std::unique_lock<std::mutex>& lock, std::uint32_t target);
  std::optional<std::uint32_t> retarget_to_;  // set by on_roster, done by run()
  std::string target_lost_;                   // holding: the target left, no retarget
  std::string hold_announced_;
  comm::Participant participant_;
  comm::Writer<twr::VelocityCommand> cmd_writer_;
  comm::Writer<twr::TrackerStatus> status_writer_;

  std::mutex mutex_;
  std::condition_variable cv_;
  std::optional<twr::RobotState> own_, target_;
  std::optional<std::uint64_t> answered_;
  twr::VelocityCommand last_command_;
  std::uint64_t commands_sent_ = 0;
  std::int64_t last_status_tick_ = -1;
  double loop_sum_us_ = 0.0, loop_max_us_ = 0.0;
  // Own state, measured where the controller runs: write -> held, and inter-arrival.
  core::LatencyHistogram hop_{50'000}, interarrival_{200'000};
  std::int64_t last_own_arrival_ns_ = 0;
  std::chrono::steady_clock::time_point last_state_;
  bool got_state_ = false;
  int run_end_ = -1;  // 0 finished, 2 aborted
  std::optional<bool> lockstep_;  // from the roster
  std::string end_detail_, roster_error_;
  // Sample checks of the own and the target's state topic.
  guard::StateGuard own_guard_, target_guard_;
  std::uint64_t roster_epoch_ = 0;
  std::uint64_t drops_reported_ = 0;
  twr::TrackerStatus last_status_;
  std::chrono::steady_clock::time_point last_status_write_;
  // This process's claim on the id.
  std::int64_t claim_ns_ = 0;
  std::uint32_t pid_ = 0;
  mutable std::mutex claim_mutex_;  // for claim_lost_ (on_claim does not take mutex_)
  std::string claim_lost_;
  std::condition_variable work_cv_;  // kThread: wakes the worker
  bool work_ = false, resend_ = false, stop_ = false;
  std::thread thread_;  // kThread worker or rate timer

  // Readers last: their callbacks use the members above and stop when they are destroyed.
  std::unique_ptr<comm::Reader<twr::Roster>> roster_reader_;
  std::unique_ptr<comm::Reader<twr::TrackerStatus>> claim_reader_;
  std::unique_ptr<comm::Reader<twr::RobotState>> own_reader_, target_reader_;
};

}  // namespace twr::robot
