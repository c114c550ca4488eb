#pragma once
// The live world process: owns physics for every robot, publishes the roster and every
// state over DDS, and steps either in lockstep with the robots or on the wall clock.
//
// The rules of both modes are one state machine, protocol/world_loop.hpp (docs/design.md
// "The world's rules"); sim_world/live_run.hpp carries out its actions.
//
// Lockstep (docs/design.md "The lockstep protocol"): the roster is fixed before step 0,
// and stepping starts once every endpoint has matched. State k goes to every robot; a
// command answers it only if it carries state_seq k, duplicates are ignored. The world
// re-sends state k every resend period until every answer is in, so a lost best-effort
// sample only costs time. No wall-clock timeout changes a result; a robot silent for
// silence_timeout aborts the run, named.
//
// Real-time: step k + 1 is due at t0 + (k + 1) / rate on CLOCK_MONOTONIC (absolute
// deadlines, clock_nanosleep TIMER_ABSTIME). Each robot moves with its newest command
// (zero-order hold); a command for state k not in by the time step k + 1 is due counts
// as a late step; a command older than cmd_timeout brakes its robot at the wheels'
// acceleration limit. A step that starts after its deadline is an overrun: counted and
// reported, and the schedule is kept (no silent stretching).

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "comm/transport.hpp"
#include "core/defaults.hpp"
#include "core/latency.hpp"
#include "sim_world/offline.hpp"

namespace twr::sim {

struct LiveConfig {
  int domain = 0;
  comm::Transport transport;
  std::vector<ScenarioRobot> robots;  ///< the roster; robots[i].target = -1 for a leader
  WheelLimits limits;
  double robot_radius =
      core::kDefaultRobotRadius;    ///< collision if two centres are closer than twice this [m]
  int monitors = 0;                 ///< step only once this many monitors read every state
  double dt = 0.001;                ///< [s]; real-time: 1 / rate_hz
  std::uint64_t steps = 0;          ///< run states 0..steps; 0 = until SIGINT/SIGTERM
  std::string record_path;          ///< CSV recording; empty = none
  double start_timeout_s = 60.0;    ///< for discovery of every endpoint [s]
  double silence_timeout_s = 5.0;   ///< lockstep: a robot answering nothing this long aborts [s]
  double resend_period_s = 0.02;    ///< lockstep: re-send state k if answers are missing [s]
  double rate_hz = core::kDefaultWorldRateHz;        ///< real-time step rate [Hz]
  double cmd_timeout_s = core::kDefaultCmdTimeoutS;  ///< real-time: older commands brake the robot;
                                                     ///< both modes: another writer takes over a
                                                     ///< robot whose writer is silent this long [s]
  /// Real time: a robot whose commands have stopped for this long leaves the world
  /// (WorldLink::remove_robot) [s]; 0: never.
  double remove_after_s = 0.0;
  double noise_pos_m = 0.0;         ///< std dev of the published x, y [m]
  double noise_psi_rad = 0.0;       ///< std dev of the published psi [rad]
  std::uint64_t seed = 1;           ///< for the noise
  /// One twr::StateBatch per step on twr/world/states instead of a state per robot on
  /// twr/<id>/state (docs/scale.md "Batched states"); the robots and monitors read it.
  bool state_batch = false;
  bool progress = true;             ///< a progress line on stderr every few seconds
  /// Polled by the world: true ends the run, stopped (twr-sim: after SIGINT/SIGTERM).
  /// Empty: never.
  std::function<bool()> stop_requested;
};

struct LiveSummary {
  std::uint64_t steps = 0;          ///< last step reached
  double wall_s = 0.0;              ///< wall time of the stepping loop [s]
  std::uint64_t resends = 0;        ///< lockstep: states published again for a missing answer
  std::uint64_t late_steps = 0;     ///< real-time, over every robot
  std::uint64_t overruns = 0;       ///< real-time: steps started after their deadline
  double max_lateness_us = 0.0;     ///< real-time: worst step start after its deadline [us]
  std::uint64_t braking_steps = 0;  ///< real-time: robot-steps braked for a stale command
  std::uint64_t cmd_drops = 0;      ///< commands dropped by the sample checks and the world's rules
  std::size_t max_cmd_writers = 1;  ///< most writers heard at once on one robot's cmd topic
  /// Latency percentiles [us] and sample count.
  struct Percentiles {
    std::uint64_t n = 0;
    double p50 = 0, p90 = 0, p99 = 0, p999 = 0, max = 0;
  };
  Percentiles loop;     ///< state k published -> the command answering k received
  Percentiles cmd_hop;  ///< a robot's command write -> the world has it (one way)
  Percentiles step_loop;  ///< step k's first state write -> a command answering k received
  std::vector<std::uint64_t> late_per_robot;  ///< real-time, in roster order
  Proximity proximity;
  bool collision = false;
  bool interrupted = false;         ///< stopped (LiveConfig::stop_requested)
  std::string record_error;         ///< what the --record file lost; empty: nothing
};

/// Percentiles of a histogram, for a summary.
LiveSummary::Percentiles percentiles(const core::LatencyHistogram& h);

/// Runs the lockstep world. Throws std::runtime_error naming what failed (discovery
/// timeout: which robot's endpoints are missing; a silent robot: which one).
LiveSummary run_lockstep_world(const LiveConfig& config);

/// Runs the real-time world (see above). Throws std::runtime_error naming what failed.
LiveSummary run_realtime_world(const LiveConfig& config);

/// twr-sim --rate's range [Hz] (twr-convoy checks a launch file's world.rate_hz against it).
inline constexpr double kMinRateHz = 1.0, kMaxRateHz = 10000.0;

/// The real-time recording's columns: the offline runner's, then per robot and step the
/// state seq its applied command answered (empty before any command), whether that
/// command was late (1) and whether the robot was braking for a stale command (1).
inline constexpr const char* kRealtimeCsvHeader =
    "t,robot,target,x,y,psi,u,r,x_e,y_e,psi_e,answered_seq,late,braking";

}  // namespace twr::sim
