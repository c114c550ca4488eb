#pragma once
// The world's robots from a YAML file:
//
//   robot_radius: 0.15                      # [m], optional
//   limits: {max_wheel_speed: 1.5, max_wheel_accel: 3.0, track_width: 0.3}   # optional
//   robots:
//     - {id: 0, pose: [0, 0, 0]}            # x [m], y [m], psi [rad]; no target: leader
//     - {id: 1, target: 0, pose: [-0.5, 0, 0]}

#include <string>
#include <vector>

#include "sim_world/offline.hpp"

namespace twr::sim {

/// Reads `path` into a scenario (robots, limits, radius; the rest keeps `defaults`).
/// Throws std::invalid_argument naming the file, the field and the bad value.
Scenario read_world_file(const std::string& path, Scenario defaults);

/// "" when every robot's targets lead to a leader; else what is wrong ("robot 3 tracks
/// itself", "robots 1 -> 2 -> 1 track each other in a cycle ...").
std::string target_cycle(const std::vector<ScenarioRobot>& robots);

}  // namespace twr::sim
