// The robot loop's answers to the world's roster (a new run, a lost target, a roster that
// does not list this robot) and to another process's claim on this robot's id.
#include <algorithm>
#include <string>

#include "protocol/robot_loop.hpp"

namespace twr::protocol {

Actions RobotLoop::on_roster(const RosterIn& roster, std::int64_t now) {
  now_ = now;
  Actions out;
  if (phase_ == Phase::kDone) return out;
  if (roster.epoch != roster_epoch_) {
    const bool another_run = roster_epoch_ != 0 && (got_state_ || phase_ == Phase::kHolding);
    roster_epoch_ = roster.epoch;
    if (another_run) {
      // A new world: its steps start again at 0 and its robots at their start poses.
      own_.reset();
      target_.reset();
      answered_.reset();
      last_status_tick_ = -1;
      if (hooks_.new_run) hooks_.new_run();
      phase_ = !config_.resume_on_new_world ? Phase::kStopped
               : commands_sent_ > 0         ? Phase::kTracking
                                            : Phase::kWaiting;
      last_state_ns_ = now;  // the new world's states are on their way
      out.notes.push_back(
          "a new world run (epoch " + std::to_string(roster_epoch_) +
          "): " + (phase_ == Phase::kStopped ? "staying stopped until SIGUSR1" : "resuming"));
    }
  }
  bool listed = false;
  const std::int32_t want = config_.target ? static_cast<std::int32_t>(*config_.target) : -1;
  bool target_listed = false;
  for (const RosterIn::Entry& t : roster.robots)
    target_listed = target_listed || static_cast<std::int32_t>(t.id) == want;
  for (const RosterIn::Entry& e : roster.robots) {
    if (e.id != config_.id) continue;
    listed = true;
    if (e.target != want && want >= 0 && !target_listed && target_lost_.empty() && !retarget_to_) {
      // The target left the world; the roster names the robot it tracked.
      if (config_.retarget_on_lost && e.target >= 0) {
        retarget_to_ = static_cast<std::uint32_t>(e.target);
      } else {
        target_lost_ = "target " + std::to_string(want) + " left the world: holding (zero command)";
      }
    } else if (e.target != want && !(want >= 0 && !target_listed)) {
      roster_error_ =
          Exit{Exit::Kind::kError, 1,
               "the world's roster has robot " + std::to_string(config_.id) + " tracking " +
                   std::to_string(e.target) + ", this process tracks " + std::to_string(want)};
    }
  }
  if (!listed) {
    roster_error_ = Exit{Exit::Kind::kError, 1,
                         "robot " + std::to_string(config_.id) + " is not in the world's roster"};
  }
  lockstep_ = roster.lockstep;
  if (roster.state == RunState::kFinished) roster_end_ = Exit{Exit::Kind::kEnd, 0, roster.detail};
  if (roster.state == RunState::kAborted) roster_end_ = Exit{Exit::Kind::kEnd, 2, roster.detail};
  check(now, out);
  return out;
}

Actions RobotLoop::on_claim(const ClaimIn& claim, std::int64_t now) {
  now_ = now;
  Actions out;
  // Key 0 is no claim (a status of another kind of writer, or forged with its fields left zero).
  if (phase_ == Phase::kDone || claim.key == config_.claim_key || claim.key == 0) return out;
  if (claim_settled(now)) {
    // This process holds the id: another claim (a late duplicate, a forged status) changes
    // nothing here; the other process gives way when it sees this one's settled status.
    if (std::find(claims_ignored_.begin(), claims_ignored_.end(), claim.key) ==
            claims_ignored_.end() &&
        claims_ignored_.size() < 16) {
      claims_ignored_.push_back(claim.key);
      out.notes.push_back("another process claims robot id " + std::to_string(config_.id) + " (" +
                          claim.who + "): this process holds the id and goes on");
    }
    return out;
  }
  if (!claim.settled && claim.key > config_.claim_key) return out;  // it gives way
  claim_lost_ =
      Exit{Exit::Kind::kIdInUse, 2,
           "robot id " + std::to_string(config_.id) + " is already taken by " + claim.who +
               (claim.settled ? ", which holds it"
                              : ", started at the same time (the lower claim key keeps it)") +
               "; this process does not start"};
  check(now, out);
  return out;
}

}  // namespace twr::protocol
