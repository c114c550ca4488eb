#pragma once
// The world's protocol rules as a pure state machine: when to step, which command each
// robot moves with, when a robot is braked, removed, or aborts the run. No DDS, no
// threads, no signals and no clock of its own: every event carries its time
// (CLOCK_MONOTONIC [ns] in the live world, anything monotonic in a test). The offline
// runner, the lockstep world and the real-time world drive this one machine; the
// adapters turn its actions into physics, DDS writes and recordings
// (docs/design.md "The world's rules").
//
// Events: start(now) once every robot's endpoints matched, on_command (a command that
// passed the field checks), tick(now), stop(now). Each returns the actions to carry out,
// in order (a reference to a buffer reused by the next event).
//
// The command acceptance rule (both modes):
//   - seq is counted per writer (the sample's writer key): a writer's command with a
//     lower seq than that writer's last is dropped (an equal one is a repeat: the step
//     rules ignore a duplicate answer).
//     No writer's samples touch another's counter, so no single sample locks a stream;
//   - the robot's writer is the one whose commands were last used. Another writer's are
//     not used while it lives (heard within takeover_ns); with a seq at or below the
//     robot writer's they are dropped as the old per-robot seq rule would. Once the
//     robot's writer is silent that long, another takes over (a restarted robot, which
//     counts from seq 0 again);
//   - a command answering a state the world has not published (state_seq beyond the
//     current step) is no answer: dropped and counted;
//   - a HOLD is an answer (the robot's newest word); HOLD and BRAKE mean zero speed,
//     whatever u and r they carry.
// Lockstep: step k + 1 once every robot's answer for k is in (the first per robot;
// a HOLD answers the current step whatever its state_seq); states k are re-sent every
// resend period while answers are missing; a robot heard from by no command for
// silence_timeout while its answer is missing ends the run, aborted, named.
// Real time: step k + 1 is due at t0 + (k + 1) period (absolute). Each robot moves with
// its newest command by state_seq (a HOLD is always newest); late: no answer to state k
// was in when step k + 1 was due; a command older than cmd_timeout brakes its robot; a
// robot without a command for remove_after leaves the world.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/defaults.hpp"
#include "core/posture.hpp"
#include "core/unicycle.hpp"

namespace twr::protocol {

enum class Mode : std::uint8_t { kTrack, kBrake, kHold };

/// A received command, as the adapter saw it (the IDL sample plus who wrote it and when).
struct Command {
  std::size_t robot = 0;        ///< roster index
  std::uint64_t writer = 0;     ///< key of the writer (its publication GUID, hashed)
  std::uint64_t seq = 0;        ///< the writer's counter
  std::uint64_t state_seq = 0;  ///< the state it answers
  Mode mode = Mode::kTrack;
  double u = 0.0, r = 0.0;
  std::optional<core::PostureError> error;  ///< the error it acted on
  std::int64_t received_ns = 0;
};

/// The velocity the wheels are told: u, r for TRACK; zero for HOLD and BRAKE.
core::Velocity commanded_velocity(const Command& c);

struct WorldLoopConfig {
  std::size_t robots = 0;
  std::vector<std::string> labels;  ///< per robot, for messages ("robot 2 (follower of 1)")
  bool lockstep = true;
  std::uint64_t steps = 0;                    ///< run states 0..steps; 0 = until stopped
  double dt = 0.001;                          ///< sim time per step [s] (real time: the period)
  std::int64_t resend_ns = 20'000'000;        ///< lockstep
  std::int64_t silence_ns = 5'000'000'000;    ///< lockstep
  std::int64_t cmd_timeout_ns =
      static_cast<std::int64_t>(core::kDefaultCmdTimeoutS * 1e9);  ///< real time
  std::int64_t remove_after_ns = 0;           ///< real time; 0: never
  /// A writer counts as one of a robot's writers while heard within this window.
  std::int64_t writer_window_ns = 1'000'000'000;
  /// Another writer's commands are taken only once the robot's writer (the one whose
  /// commands were last used) has been silent this long.
  std::int64_t takeover_ns = 500'000'000;
  /// Throws std::invalid_argument naming the field and the value.
  void validate() const;
};

enum class EndCode : std::uint8_t { kFinished, kStopped, kAborted };

struct Action {
  enum Kind : std::uint8_t {
    kPublishStates,  ///< publish every robot's state of step k
    kResend,         ///< publish step k's states again (same content, new stamps)
    kRecord,         ///< record step k with plan()
    kStep,           ///< integrate step k -> k + 1 with plan()'s velocities
    kBrake,          ///< robot starts braking (its newest command is older than the timeout)
    kRemove,         ///< robot leaves the world
    kPublishRoster,  ///< the roster changed
    kPublishStatus,  ///< world status of step k (10 Hz of sim time)
    kWriters,        ///< robot's cmd topic has `count` writers (reported when above 1)
    kEnd,            ///< the run is over: code, why
  } kind = kPublishStates;
  std::uint64_t k = 0;
  std::size_t robot = 0;
  std::size_t count = 0;
  EndCode code = EndCode::kFinished;
  std::string why;
};

/// What each robot does at the step being recorded and integrated.
struct PlanEntry {
  core::Velocity velocity;                  ///< zero when braking
  std::optional<core::PostureError> error;  ///< of the applied command; empty when braking
  std::optional<std::uint64_t> answered;    ///< state_seq of the applied command
  bool late = false;                        ///< real time
  bool braking = false;                     ///< real time
};

/// Per robot, for the status and the summary.
struct RobotView {
  std::optional<std::uint64_t> answered;
  std::int64_t received_ns = 0;  ///< of the kept command; 0: none yet
  std::uint64_t late_steps = 0;
  std::uint64_t drops_seq = 0;          ///< a writer's seq went backwards
  std::uint64_t drops_unpublished = 0;  ///< answered a state not published
  std::size_t writers = 0;              ///< writers heard within the window
  bool braking = false;
  bool removed = false;
};

/// Why the last command was dropped.
enum class Drop : std::uint8_t {
  kNone,
  kSeqRepeated,   ///< another writer's, while the robot's own lives, at the same seq as the robot's
  kSeqBackwards,  ///< below the writer's own last seq, or (another writer's) below the robot's
  kUnpublished,   ///< answers a state the world has not published
};

enum class Verdict : std::uint8_t {
  kAnswer,   ///< a first answer to a state, kept (lockstep: this step's answer)
  kKept,     ///< kept, not a first answer (real time: a newer word for a state already answered)
  kIgnored,  ///< a repeat, a duplicate or stale answer: heard, not used
  kDropped,  ///< counted in the robot's drops, never used
};

class WorldLoop {
 public:
  /// Throws std::invalid_argument for a bad config.
  explicit WorldLoop(WorldLoopConfig config);

  /// Every robot's endpoints matched: state 0 goes out (real time: t0 = now).
  const std::vector<Action>& start(std::int64_t now);
  /// A command that passed the field checks. `verdict()` tells what became of it.
  const std::vector<Action>& on_command(const Command& c);
  /// Time passes: lockstep re-sends and silence; real time steps when a deadline is due.
  const std::vector<Action>& tick(std::int64_t now);
  /// SIGINT/SIGTERM or the like: the run ends, stopped.
  const std::vector<Action>& stop(std::int64_t now);

  Verdict verdict() const noexcept { return verdict_; }
  Drop drop() const noexcept { return drop_; }
  /// The step whose states are published.
  std::uint64_t step() const noexcept { return k_; }
  bool started() const noexcept { return started_; }
  bool ended() const noexcept { return ended_; }
  /// Real time: when the next step is due [ns].
  std::int64_t next_deadline() const noexcept;
  const std::vector<PlanEntry>& plan() const noexcept { return plan_; }
  const RobotView& robot(std::size_t i) const { return view_.at(i); }
  std::size_t size() const noexcept { return c_.robots; }

  std::uint64_t resends() const noexcept { return resends_; }
  std::uint64_t overruns() const noexcept { return overruns_; }
  std::int64_t max_lateness_ns() const noexcept { return max_lateness_ns_; }
  std::uint64_t braking_steps() const noexcept { return braking_steps_; }
  std::uint64_t late_steps() const noexcept;
  std::uint64_t drops() const noexcept;

  static constexpr std::size_t kMaxWriters = 8;  ///< per robot; the least recently heard goes, never the robot's own

 private:
  struct WriterEntry {
    std::uint64_t key = 0;
    std::uint64_t last_seq = 0;
    std::int64_t heard_ns = 0;
  };
  Action& emit(Action::Kind kind, std::size_t robot = 0);
  Verdict accept_seq(const Command& c);
  bool other_writer_while_robot_lives(const Command& c);
  void count_writers(std::size_t i, std::int64_t now);
  void lockstep_answer(const Command& c);
  void realtime_offer(const Command& c);
  void advance(std::int64_t now);  // record k, then end or step to k + 1
  void status_if_due();
  void end(EndCode code, std::string why);

  WorldLoopConfig c_;
  std::vector<Action> out_;
  Verdict verdict_ = Verdict::kIgnored;
  Drop drop_ = Drop::kNone;
  std::vector<std::optional<std::uint64_t>> primary_;  // per robot: the writer last used
  bool started_ = false, ended_ = false;
  std::uint64_t k_ = 0;
  std::int64_t t0_ = 0, period_ns_ = 0, last_send_ns_ = 0, step_start_ns_ = 0;
  std::int64_t status_tick_ = -1;
  std::vector<std::vector<WriterEntry>> writers_;
  std::vector<std::size_t> reported_writers_;
  std::vector<std::optional<Command>> kept_;  // lockstep: answer to k; real time: newest
  std::vector<std::int64_t> heard_ns_;
  std::size_t answered_ = 0;
  std::vector<PlanEntry> plan_;
  std::vector<RobotView> view_;
  std::uint64_t resends_ = 0, overruns_ = 0, braking_steps_ = 0;
  std::int64_t max_lateness_ns_ = 0;
};

/// A participant, as the adapter names the matched endpoints' owners (comm/: its GUID
/// prefix in hex).
using ParticipantKey = std::string;

/// The per-robot endpoint rule: robot i is matched once one participant both writes its
/// cmd topic and reads its own state topic (and, for a follower, its target's state
/// topic). A reader alone (a monitor's) cannot stand in for a missing robot's.
bool robot_matched(const std::vector<ParticipantKey>& cmd_writers,
                   const std::vector<ParticipantKey>& own_state_readers,
                   const std::vector<ParticipantKey>* target_state_readers);

/// The batch topic's rule (twr-sim --state-batch, twr/world/states): the world steps once
/// every robot is matched by robot_matched() with the batch's readers as its own and its
/// target's state readers, and the batch topic has `matched` >= robots + monitors readers
/// (every robot and every monitor reads it). How many readers are still missing (0: none).
int batch_readers_missing(int matched, std::size_t robots, int monitors);

}  // namespace twr::protocol
