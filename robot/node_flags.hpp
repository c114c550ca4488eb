#pragma once
// The flags every robot process (leader, follower) shares, and the NodeConfig they make.

#include <CLI/CLI.hpp>
#include <limits>
#include <string>

#include "cli/dds_flags.hpp"
#include "robot/robot_node.hpp"

namespace twr::robot {

struct NodeFlags {
  cli::DdsFlags dds;
  cli::LoopFlags loop;
  double start_timeout_s = 60.0;
  double silence_timeout_s = 5.0;
  std::string on_world_lost = "hold";     ///< hold | exit
  std::string on_world_restart = "resume";  ///< resume | stay
  std::string on_target_lost = "hold";      ///< hold | retarget
  bool state_batch = false;                 ///< --state-batch
};

/// Adds --start-timeout, --silence-timeout, --on-world-lost, --on-world-restart, the DDS
/// flags and the control-loop flags.
void add_node_flags(CLI::App& app, NodeFlags& flags);

/// The node's configuration; throws std::invalid_argument for a bad --transport, or
/// --state-batch with --secure.
NodeConfig node_config(const NodeFlags& flags, std::string process_name, std::uint32_t id);

}  // namespace twr::robot
