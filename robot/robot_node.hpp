#pragma once
// What the leader and follower processes share: one robot's DDS endpoints, as an adapter
// over protocol::RobotLoop (the robot's rules: the answer rule, rate mode, timeouts,
// holds, restarts, re-targeting, the id claim, the status; see protocol/robot_loop.hpp).
//
// The listeners turn samples into events and post them to one executor: a queue drained
// by one thread at a time. With Executor::kListener the thread that posts drains it (the
// DDS listener thread, or run()'s thread for ticks); with kThread a thread of the node's
// own does. The drainer runs the sample checks (guard::StateGuard: a dropped sample only
// counts), calls the loop, and performs the returned actions outside the queue's lock:
// it writes the commands and the status. run()'s thread makes the readers a re-target
// asks for, ticks the loop (timeouts, holds, rate mode), turns the signals its caller
// polls into events, and returns or throws on the loop's exit.

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <variant>

#include "comm/participant.hpp"
#include "comm/reader.hpp"
#include "comm/writer.hpp"
#include "core/latency.hpp"
#include "guard/sample_guard.hpp"
#include "protocol/robot_loop.hpp"
#include "protocol/world_source.hpp"

namespace twr::robot {

/// The robot's decision for one step: the command and, for a follower, its status fields.
struct Decision {
  twr::VelocityCommand command;  ///< u, r, mode, has_error, x_e, y_e, psi_e filled in
  double gap = 0.0;              ///< distance to the target [m]
  double spacing_l2 = 0.0;       ///< sqrt(sum x_e^2 dt) so far [m s^0.5]
  std::uint64_t inputs_dropped = 0, held_steps = 0;
  double input_age_s = 0.0;        ///< age of the own state acted on [s]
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
  /// The robot's rules (id, target, process and participant name, domain, controller,
  /// timeouts, what to do when the world or the target is lost). claim_key is drawn by the
  /// node: a value here is replaced.
  protocol::LoopConfig loop;
  comm::Transport transport;
  Executor executor = Executor::kListener;
  /// Read every state from twr/world/states (twr::StateBatch) instead of twr/<id>/state.
  bool state_batch = false;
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
/// Called at most once per world step, on the thread that drains the node's queue. Must not throw.
using ControlFn = std::function<Decision(const twr::RobotState& own, const twr::RobotState* target,
                                         const StepClock& clock)>;
/// Each new state (own: true for the robot's own, false for its target's), in seq order per
/// topic, with the CLOCK_MONOTONIC time it was received, before any control call.
using InputFn =
    std::function<void(bool own, const twr::RobotState& state, const StepClock& received)>;

/// What run() polls for signals (the process's main reads its signal flags; the node reads
/// none itself).
struct Signals {
  std::function<int()> stop;          ///< the signal that asked to stop (SIGINT, SIGTERM), or 0
  std::function<unsigned()> resumes;  ///< resume requests so far (SIGUSR1)
};

class RobotNode {
 public:
  /// Creates the participant and endpoints; throws std::runtime_error naming what failed.
  RobotNode(const NodeConfig& config, ControlFn control, InputFn on_input = {},
            NewRunFn on_new_run = {});
  ~RobotNode();

  /// Blocks until the world reports the run finished (returns 0) or aborted (returns 2),
  /// a stop signal (returns 128 + signal), or a timeout or a roster that contradicts the
  /// configuration (throws std::runtime_error naming it); another process keeping the id
  /// throws IdInUse.
  int run(const Signals& signals);

 private:
  std::string discovered() const;
  struct StateEvent {
    bool own;
    twr::RobotState state;
    std::uint64_t participant;  // the writer's (comm::SampleOrigin)
  };
  struct BatchEvent {  // NodeConfig::state_batch
    twr::StateBatch batch;
    std::uint64_t participant;
  };
  struct RosterEvent {
    twr::Roster roster;
    std::uint64_t participant;
  };
  struct ClaimEvent {
    twr::TrackerStatus status;
  };
  struct TickEvent {};
  struct StopEvent {
    int signal;
  };
  struct ResumeEvent {};
  using Event = std::variant<StateEvent, BatchEvent, RosterEvent, ClaimEvent, TickEvent, StopEvent,
                             ResumeEvent>;

  // `b` in the storage of a batch already handled (spare_batches_), if there is one.
  twr::StateBatch copy_batch(const twr::StateBatch& b);
  // Queues `e`; drains the queue on this thread if `here` and no thread drains it now.
  void post(Event e, bool here);
  void drain();
  protocol::Actions handle(Event& e, std::int64_t now);
  protocol::Actions handle_roster(const RosterEvent& r, std::int64_t now);
  protocol::Actions apply_roster(const twr::Roster& roster, std::int64_t now);
  protocol::Actions handle_batch(const BatchEvent& b, std::int64_t now);  // node_batch.cpp
  // world_source_'s verdict on a state or batch of `participant`; a foreign one is counted
  // in `guard` as DROP_FOREIGN_WRITER with its seq and reported once per participant.
  protocol::WorldSource::Verdict judge_source(std::uint64_t participant, std::uint64_t seq,
                                              guard::StateGuard& guard, std::int64_t now);
  void perform(const protocol::Actions& a);
  void write_status(const protocol::Status& s);  // node_status.cpp
  void worker_loop();
  void retarget(std::uint32_t target);
  bool drain_on_listener() const noexcept { return config_.executor == Executor::kListener; }

  NodeConfig config_;
  ControlFn control_;
  InputFn on_input_;
  NewRunFn on_new_run_;
  comm::Participant participant_;
  comm::Writer<twr::VelocityCommand> cmd_writer_;
  comm::Writer<twr::TrackerStatus> status_writer_;
  // This process's claim on the id: the key decides; claim_ns and pid name it (same host).
  std::uint64_t claim_key_;
  std::int64_t claim_ns_;
  std::uint32_t pid_;

  // Touched only by the thread that drains the queue.
  protocol::RobotLoop loop_;
  guard::StateGuard own_guard_, target_guard_;  // sample checks of the own and the target's topic
  // Whose states and rosters are believed (the world's participant), and the newest roster
  // of another participant, kept for a takeover by a restarted world.
  protocol::WorldSource world_source_;
  std::optional<twr::Roster> kept_roster_;
  std::uint64_t foreign_reported_ = 0;  // the last foreign participant named in the log
  std::uint64_t roster_epoch_ = 0;
  std::uint64_t rosters_dropped_ = 0;                                 // by guard::roster_fault
  std::optional<std::pair<std::uint64_t, std::int64_t>> last_stamp_;  // command seq, its stamp

  std::mutex mutex_;                 // the queue and what the drainer hands to run()
  std::condition_variable cv_;       // wakes run()
  std::condition_variable work_cv_;  // kThread: wakes the worker
  std::deque<Event> queue_;
  std::vector<twr::StateBatch> spare_batches_;  // handled batches' storage (copy_batch)
  bool draining_ = false, stop_ = false;
  std::int64_t next_tick_ns_ = 0;
  std::optional<std::uint32_t> retarget_to_;
  std::optional<protocol::Exit> exit_;
  std::thread thread_;  // kThread worker

  // Readers last: their callbacks use the members above and stop when they are destroyed.
  std::unique_ptr<comm::Reader<twr::Roster>> roster_reader_;
  std::unique_ptr<comm::Reader<twr::TrackerStatus>> claim_reader_;
  std::unique_ptr<comm::Reader<twr::RobotState>> own_reader_, target_reader_;
  std::unique_ptr<comm::Reader<twr::StateBatch>> batch_reader_;  // state_batch: instead of those
};

}  // namespace twr::robot
