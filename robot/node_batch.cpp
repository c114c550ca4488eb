// RobotNode with --state-batch: one twr::StateBatch per world step carries the own state
// and the target's; each entry used goes through the same checks as a sample of its robot's
// state topic, then to the loop as that sample would.

#include "guard/state_batch.hpp"
#include "robot/convert.hpp"
#include "robot/robot_node.hpp"

namespace twr::robot {

namespace {

// b's actions after a's, as if the caller had performed a first.
void append(protocol::Actions& a, protocol::Actions b) {
  a.commands.insert(a.commands.end(), b.commands.begin(), b.commands.end());
  if (b.status) a.status = std::move(b.status);
  if (b.retarget) a.retarget = b.retarget;
  a.notes.insert(a.notes.end(), b.notes.begin(), b.notes.end());
  if (b.exit) a.exit = std::move(b.exit);
}

}  // namespace

protocol::Actions RobotNode::handle_batch(const BatchEvent& e, std::int64_t now) {
  // Not even checked until the world's mode is known (as handle() does for a state).
  if (!loop_.accepts_states()) return {};
  const twr::StateBatch& batch = e.batch;
  // A batch of another participant than the world's: dropped whole, counted once.
  switch (judge_source(e.participant, batch.seq(), own_guard_, now)) {
    case protocol::WorldSource::Verdict::kUnknown:
      return {};
    case protocol::WorldSource::Verdict::kForeign:
      return loop_.on_dropped(now);
    default:
      break;
  }
  const std::optional<std::uint32_t> target = loop_.target();
  const guard::BatchPick pick = guard::pick_entries(batch, config_.loop.id, target);
  // Each entry as a sample of its own topic: a bad target entry does not stop the own.
  bool dropped = false;
  if (pick.own_drop) own_guard_.count_drop(*pick.own_drop, batch.seq(), 0);
  if (pick.target_drop) target_guard_.count_drop(*pick.target_drop, batch.seq(), 0);
  protocol::Actions out;
  if (pick.target != nullptr) {
    if (target_guard_.check(*pick.target, now).kind == guard::Verdict::kDrop) {
      dropped = true;
    } else {
      out = loop_.on_state(false, from_idl(*pick.target), now);
      if (out.exit) return out;
    }
  }
  if (pick.own != nullptr) {
    if (own_guard_.check(*pick.own, now).kind == guard::Verdict::kDrop) {
      dropped = true;
    } else {
      append(out, loop_.on_state(true, from_idl(*pick.own), now));
    }
  }
  dropped = dropped || pick.own_drop || pick.target_drop;
  if (dropped && !out.exit) append(out, loop_.on_dropped(now));
  return out;
}

}  // namespace twr::robot
