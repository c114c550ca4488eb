#pragma once
// The offline runner: a whole scenario in one process, no DDS, with the same core code
// (world physics, leader profile, tracker) that the live processes run.

#include <cstdio>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/controllers.hpp"
#include "core/posture.hpp"
#include "core/unicycle.hpp"
#include "sim_world/world.hpp"

namespace twr::sim {

/// A robot of a scenario: the leader has target -1, a follower the id it tracks.
struct ScenarioRobot {
  int id = 0;
  int target = -1;
  core::Posture start;
};

struct Scenario {
  std::string name;
  std::vector<ScenarioRobot> robots;  ///< robots[0] is the leader
  double duration = 0.0;              ///< [s]
  WheelLimits limits;                 ///< for every robot
  std::function<core::Velocity(double)> leader_profile;
};

/// Section IV of the paper: B (the leader, id 0) at (0, 0, 0) driving eq. (32) for 2 pi s;
/// follower 1 (A) at (-0.5, 1, 90 deg). Further followers i > 1 start at (-0.5 i, i, 90 deg)
/// and track i - 1. No wheel limits.
Scenario paper_scenario(int followers = 1);

/// One robot at one step: what a recording row holds.
struct Row {
  double t = 0.0;  ///< [s]
  int robot = 0;
  int target = -1;
  core::Posture pose;
  core::Velocity velocity;
  std::optional<core::PostureError> error;  ///< to the reference; empty for the leader
};

struct OfflineOptions {
  double dt = 0.001;                    ///< [s]
  std::optional<double> duration;       ///< [s]; the scenario's when empty
  core::TrackerOptions tracker;
};

/// Runs `scenario` with every follower using `controller`. Calls `sink` for every robot at
/// every step k = 0..N, N = floor(duration / dt), in robot order. Throws
/// std::invalid_argument for bad options or a scenario that names an unknown target.
void run_offline(const Scenario& scenario, const core::ControllerSpec& controller,
                 const OfflineOptions& options, const std::function<void(const Row&)>& sink);

/// The recording's columns, in order: t,robot,target,x,y,psi,u,r,x_e,y_e,psi_e.
inline constexpr const char* kCsvHeader = "t,robot,target,x,y,psi,u,r,x_e,y_e,psi_e";

/// Writes one row in the recording format: numbers with %.17g (round-trip exact), the
/// three error fields empty for the leader.
void write_csv_row(std::FILE* out, const Row& row);

}  // namespace twr::sim
