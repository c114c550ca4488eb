#include "sim_world/command_slot.hpp"

namespace twr::sim {

bool CommandSlot::offer(const twr::VelocityCommand& c, std::int64_t now_ns) {
  // A HOLD answers no state (state_seq 0): the robot's newest word, always kept.
  if (c.mode() != twr::HOLD && cmd && c.state_seq() < cmd->state_seq()) return false;
  cmd = c;
  received_ns = now_ns;
  return true;
}

core::Velocity commanded_velocity(const twr::VelocityCommand& c) {
  if (c.mode() != twr::TRACK) return {};  // HOLD and BRAKE mean zero
  return {c.u(), c.r()};
}

}  // namespace twr::sim
