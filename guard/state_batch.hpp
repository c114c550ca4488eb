#pragma once
// The entries of one twr::StateBatch (twr/world/states, twr-sim --state-batch) that a
// reader acts on. Pure: no DDS, no clock. Each entry used then goes through the reader's
// StateGuard of that robot, as a sample of twr/<id>/state would.
//
// The own entry and (a follower's) the target's are picked apart: each is dropped, and
// counted as its topic's sample would be, when
//   - it is missing, or there twice (twr::DROP_WRONG_ID: no one entry carries the id the
//     reader expects);
//   - it disagrees with the batch's seq, sim_time or stamp_ns (twr::DROP_OUT_OF_LIMITS),
//     or the batch's sim_time is NaN or Inf (twr::DROP_NON_FINITE).
// Entries of other robots are not looked at (the robot does not use them).

#include <twr.h>

#include <cstdint>
#include <optional>
#include <string>

namespace twr::guard {

struct BatchPick {
  const twr::RobotState* own = nullptr;     ///< set unless own_drop
  const twr::RobotState* target = nullptr;  ///< a follower's target; set unless target_drop
  std::optional<twr::DropReason> own_drop, target_drop;  ///< why an entry cannot be used
  std::string detail;  ///< with a drop: e.g. "no entry for robot 3" (the target's if both)
};

/// Picks robot `own`'s entry and, when set, robot `target`'s from `batch`.
BatchPick pick_entries(const twr::StateBatch& batch, std::uint32_t own,
                       std::optional<std::uint32_t> target);

/// Why `entry` cannot be a state of `batch` (its seq, sim_time or stamp_ns differ from the
/// batch's, or the batch's sim_time is not finite), or nothing.
std::optional<twr::DropReason> entry_fault(const twr::StateBatch& batch,
                                           const twr::RobotState& entry) noexcept;

}  // namespace twr::guard
