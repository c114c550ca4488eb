#pragma once
// The live world process: owns physics for every robot, publishes the roster and every
// state over DDS, and steps in lockstep with the robots' commands.
//
// Lockstep protocol (DESIGN.md "Time"): the roster is fixed before step 0, and stepping
// starts once every endpoint has matched. State k goes to every robot; a command answers
// it only if it carries state_seq k, duplicates are ignored. The world re-sends state k
// every resend period until every answer is in, so a lost best-effort sample only costs
// time. No wall-clock timeout changes a result; a robot silent for silence_timeout
// aborts the run, named.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "comm/transport.hpp"
#include "sim_world/offline.hpp"

namespace twr::sim {

struct LiveConfig {
  int domain = 0;
  comm::Transport transport;
  std::vector<ScenarioRobot> robots;  ///< the roster; robots[i].target = -1 for a leader
  WheelLimits limits;
  double robot_radius = 0.15;       ///< collision if two centres are closer than twice this [m]
  double dt = 0.001;                ///< [s]
  std::uint64_t steps = 0;          ///< run states 0..steps; 0 = until SIGINT/SIGTERM
  std::string record_path;          ///< CSV recording; empty = none
  double start_timeout_s = 60.0;    ///< for discovery of every endpoint [s]
  double silence_timeout_s = 5.0;   ///< a robot that answers nothing for this long aborts [s]
  double resend_period_s = 0.02;    ///< re-send state k if answers are missing [s]
  bool progress = true;             ///< a progress line on stderr every few seconds
};

struct LiveSummary {
  std::uint64_t steps = 0;          ///< steps completed
  double wall_s = 0.0;              ///< wall time of the stepping loop [s]
  std::uint64_t resends = 0;        ///< states published again for a missing answer
  Proximity proximity;
  bool collision = false;
  bool interrupted = false;         ///< SIGINT/SIGTERM
};

/// Runs the lockstep world. Throws std::runtime_error naming what failed (discovery
/// timeout: which robot's endpoints are missing; a silent robot: which one).
LiveSummary run_lockstep_world(const LiveConfig& config);

}  // namespace twr::sim
