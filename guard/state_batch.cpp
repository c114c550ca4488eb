#include "guard/state_batch.hpp"

#include <cmath>

namespace twr::guard {
namespace {

// The one entry of robot `id`, or null with `why` set (missing, or there twice).
const twr::RobotState* find_entry(const twr::StateBatch& batch, std::uint32_t id,
                                  std::string& why) {
  const twr::RobotState* found = nullptr;
  for (const twr::RobotState& s : batch.states()) {
    if (s.id() != id) continue;
    if (found != nullptr) {
      why = "two entries for robot " + std::to_string(id);
      return nullptr;
    }
    found = &s;
  }
  if (found == nullptr) why = "no entry for robot " + std::to_string(id);
  return found;
}

}  // namespace

std::optional<twr::DropReason> entry_fault(const twr::StateBatch& batch,
                                           const twr::RobotState& entry) noexcept {
  if (!std::isfinite(batch.sim_time())) return twr::DROP_NON_FINITE;
  if (entry.seq() != batch.seq() || entry.sim_time() != batch.sim_time() ||
      entry.stamp_ns() != batch.stamp_ns()) {
    return twr::DROP_OUT_OF_LIMITS;
  }
  return std::nullopt;
}

BatchPick pick_entries(const twr::StateBatch& batch, std::uint32_t own,
                       std::optional<std::uint32_t> target) {
  BatchPick out;
  const auto use = [&](std::uint32_t id, std::optional<twr::DropReason>& drop) {
    std::string why;
    const twr::RobotState* e = find_entry(batch, id, why);
    if (e == nullptr) {
      drop = twr::DROP_WRONG_ID;
      out.detail = std::move(why);
      return e;
    }
    if (const auto fault = entry_fault(batch, *e)) {
      drop = fault;
      out.detail = "robot " + std::to_string(id) + "'s entry disagrees with the batch's " +
                   (*fault == twr::DROP_NON_FINITE ? "sim_time" : "seq, sim_time or stamp_ns");
      return static_cast<const twr::RobotState*>(nullptr);
    }
    return e;
  };
  out.own = use(own, out.own_drop);
  if (target) out.target = use(*target, out.target_drop);
  return out;
}

}  // namespace twr::guard
