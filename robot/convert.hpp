#pragma once
// Field-by-field conversions between the IDL types (twr.h) and protocol::RobotLoop's plain
// structs, and the static_asserts that tie the loop's enums to the IDL's.

#include <twr.h>

#include "protocol/robot_loop.hpp"
#include "robot/robot_node.hpp"

namespace twr::robot {

protocol::State from_idl(const twr::RobotState& s);
twr::RobotState to_idl(const protocol::State& s);
twr::VelocityCommand to_idl(const protocol::Command& c);
protocol::Command from_idl(const twr::VelocityCommand& c);
protocol::Decision from_idl(const Decision& d);
protocol::RosterIn from_idl(const twr::Roster& r);
/// The status less the drop counts, claim_ns and pid (the node fills those in).
void to_idl(const protocol::Status& s, twr::TrackerStatus& out);

}  // namespace twr::robot
