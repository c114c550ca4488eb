#pragma once
// The offline runner: a whole scenario in one process, no DDS, with the same core code
// (world physics, leader profile, follower step) that the live processes run.

#include <cstdio>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/controllers.hpp"
#include "core/impairment.hpp"
#include "core/posture.hpp"
#include "core/profile.hpp"
#include "core/headway.hpp"
#include "core/safety.hpp"
#include "core/spacing.hpp"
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
  core::LeaderProfile::Shape profile;  ///< the leader's; monostate is the paper's eq. (32)
  double leader_start_accel = 0.0;    ///< the leader's speed ramp from rest [m/s^2]
  core::Spacing spacing;              ///< for every follower
  double robot_radius = core::kDefaultRobotRadius;  ///< for the collision check and the safety filter [m]
  /// Every follower's safety filter (core/safety.hpp); radius and braking come from
  /// robot_radius and limits. Off by itself when the spacing is the target itself.
  bool safety = true;
  double safety_min_gap = core::kDefaultSafetyGap;  ///< [m]
};

/// The safety filter of a follower in `scenario` (and of a live follower with the same
/// settings): its radius, the wheels' acceleration limit as both robots' braking.
core::SafetyConfig safety_config(const Scenario& scenario);
/// The drive's limits for a follower's headway reference.
core::DriveLimits drive_limits(const WheelLimits& limits);

/// Section IV of the paper: B (the leader, id 0) at (0, 0, 0) driving eq. (32) for 2 pi s;
/// follower 1 (A) at (-0.5, 1, 90 deg). Further followers i > 1 start at (-0.5 i, i, 90 deg)
/// and track i - 1. No wheel limits, no spacing (gap_s = d0 = 0) and point robots (radius 0:
/// A converges onto B itself), as in the paper.
Scenario paper_scenario(int followers = 1);

/// A chain in a line: the leader at (0, 0, 0), follower i at (-i spacing, 0, 0) tracking
/// i - 1, all at rest. With spacing = d0 every follower starts on its reference.
Scenario line_scenario(int followers, double spacing_m, core::LeaderProfile::Shape profile,
                       double duration, core::Spacing spacing);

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
  double dt = 0.001;               ///< [s]
  std::optional<double> duration;  ///< [s]; the scenario's when empty
  core::TrackerOptions tracker;
  /// What every follower's input links do (in sim time), and whether it predicts; the
  /// random streams are seeded with impairment.seed + robot id, as the live follower does.
  core::Impairment impairment;
  bool compensate = false;
};

/// Closest approach of any two robot centres over the run.
struct Proximity {
  double min_distance = 0.0;  ///< [m]; infinity with fewer than two robots
  double t = 0.0;             ///< when [s]
  int a = -1, b = -1;         ///< which robots
};

/// Runs `scenario` with every follower using `controller`. Calls `sink` for every robot at
/// every step k = 0..N, N = floor(duration / dt), in robot order. Throws
/// std::invalid_argument for bad options or a scenario that names an unknown target.
Proximity run_offline(const Scenario& scenario, const core::ControllerSpec& controller,
                      const OfflineOptions& options,
                      const std::function<void(const Row&)>& sink);

/// Updates `p` with the closest pair among `states` at time t.
void track_proximity(std::span<const BodyState> states, double t, Proximity& p);

/// The recording's columns, in order: t,robot,target,x,y,psi,u,r,x_e,y_e,psi_e.
inline constexpr const char* kCsvHeader = "t,robot,target,x,y,psi,u,r,x_e,y_e,psi_e";

/// Writes one row in the recording format: numbers with %.17g (round-trip exact), the
/// three error fields empty for the leader; `extra`, when not empty, is appended as
/// further columns (",extra").
void write_csv_row(std::FILE* out, const Row& row, std::string_view extra = {});

}  // namespace twr::sim
