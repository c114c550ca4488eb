#pragma once
// The children twr-convoy starts for a launch: their argv, built with each child's typed
// builder (sim_world/sim_flags.hpp, robot/robot_flags.hpp, monitor/monitor_flags.hpp).

#include <filesystem>
#include <vector>

#include "launch/discovery.hpp"
#include "launch/launch_config.hpp"
#include "launch/supervisor.hpp"

namespace twr::launch {

/// The world, the leader, every follower and the monitor of `c`, their files in `dir`,
/// discovering and sized by `plan` (its transport, the world's niceness, the servers),
/// each through its runner if it has one. Writes dir/world.yaml for a line start.
std::vector<ChildSpec> convoy_children(const LaunchConfig& c, const std::filesystem::path& dir,
                                       const DiscoveryPlan& plan);

}  // namespace twr::launch
