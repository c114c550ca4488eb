#pragma once
// The real-time world's rule for a robot's commands, pure (no DDS; the receive time is
// passed in): which command it keeps, and what the wheels are told to do.
//
// Commands have passed the world's CommandGuard, so they arrive in seq order. Of those,
// the world keeps the newest answer: a command answering an older state than the one
// kept is stale (two writers, a re-sent answer). A HOLD answers no state (its state_seq
// is 0): it is the robot's newest word and always kept. HOLD and BRAKE mean zero,
// whatever speed they carry.

#include <twr.h>

#include <cstdint>
#include <optional>

#include "core/unicycle.hpp"

namespace twr::sim {

struct CommandSlot {
  std::optional<twr::VelocityCommand> cmd;  ///< the kept command
  std::int64_t received_ns = 0;             ///< when it was received (CLOCK_MONOTONIC)

  /// Keeps `c`, received at `now_ns`, unless it answers an older state than the kept
  /// command. Returns true when kept.
  bool offer(const twr::VelocityCommand& c, std::int64_t now_ns);
};

/// The velocity the wheels are told: u, r for TRACK; zero for HOLD and BRAKE.
core::Velocity commanded_velocity(const twr::VelocityCommand& c);

}  // namespace twr::sim
