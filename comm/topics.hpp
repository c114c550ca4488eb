// topics.hpp: topic names (docs/design.md "Topics, types and QoS"): one topic per robot
// and kind.
// Profile names to use with each: state -> "state", cmd -> "cmd", status -> "status",
// roster -> "roster" (see idl/qos_profiles.xml).
#pragma once

#include <cstdint>
#include <string>

namespace twr::comm {

// "twr/<id>/state": twr::RobotState, written by sim_world.
std::string state_topic(std::uint32_t id);
// "twr/<id>/cmd": twr::VelocityCommand, written by the leader (0) or follower <id>.
std::string cmd_topic(std::uint32_t id);
// "twr/<id>/status": twr::TrackerStatus, written by follower <id>.
std::string status_topic(std::uint32_t id);
// "twr/world/states": twr::StateBatch, written by sim_world with --state-batch (profile
// "state"): every robot's state of one step, instead of the per-robot state topics.
std::string state_batch_topic();
// "twr/roster": twr::Roster, written by sim_world.
std::string roster_topic();
// "twr/world/status": twr::WorldStatus, written by sim_world (profile "status").
std::string world_status_topic();

// QoS profile names in qos_profiles.xml (same name for writer and reader).
inline constexpr const char* kStateProfile = "state";
inline constexpr const char* kCmdProfile = "cmd";
inline constexpr const char* kStatusProfile = "status";
inline constexpr const char* kRosterProfile = "roster";

}  // namespace twr::comm
