// RobotNode: whose states and rosters the robot believes (protocol::WorldSource). The
// world is the participant of the first roster; a state, batch or roster of any other
// participant is dropped before the sample checks see it (DROP_FOREIGN_WRITER), so a forged
// burst with a huge seq moves none of the world's counters; a restarted world's roster is
// kept until the world it replaces has been silent for the takeover time.

#include <cstdio>

#include "guard/message_check.hpp"
#include "robot/robot_node.hpp"

namespace twr::robot {

protocol::WorldSource::Verdict RobotNode::judge_source(std::uint64_t participant,
                                                       std::uint64_t seq, guard::StateGuard& guard,
                                                       std::int64_t now) {
  const protocol::WorldSource::Verdict v = world_source_.on_state(participant, now);
  if (v != protocol::WorldSource::Verdict::kForeign) return v;
  guard.count_drop(twr::DROP_FOREIGN_WRITER, seq, guard.last_seq());
  if (participant != foreign_reported_) {
    foreign_reported_ = participant;
    std::fprintf(stderr, "%s: states of participant %016llx dropped: not the world's\n",
                 config_.loop.process_name.c_str(), static_cast<unsigned long long>(participant));
  }
  return v;
}

protocol::Actions RobotNode::handle_roster(const RosterEvent& e, std::int64_t now) {
  const twr::Roster& roster = e.roster;
  if (const std::string fault = guard::roster_fault(roster); !fault.empty()) {  // dropped, counted
    if (rosters_dropped_++ == 0) {
      std::fprintf(stderr, "%s: roster dropped: %s\n", config_.loop.process_name.c_str(),
                   fault.c_str());
    }
    return {};
  }
  const protocol::WorldSource::Verdict v = world_source_.on_roster(e.participant, now);
  if (v == protocol::WorldSource::Verdict::kForeign) {
    if (!kept_roster_) {
      std::fprintf(stderr,
                   "%s: roster of participant %016llx kept, not believed: the world's "
                   "participant is another (a restarted world takes over once the world is "
                   "silent)\n",
                   config_.loop.process_name.c_str(),
                   static_cast<unsigned long long>(e.participant));
    }
    kept_roster_ = roster;
    return {};
  }
  kept_roster_.reset();
  if (v == protocol::WorldSource::Verdict::kNewWorld) {
    own_guard_.reset();  // another participant's counters start again
    target_guard_.reset();
  }
  return apply_roster(roster, now);
}

}  // namespace twr::robot
