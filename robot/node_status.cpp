// RobotNode's status topic: the loop's status with what the node adds (the sample checks'
// drop counts, the claim's CLOCK_MONOTONIC time and pid).

#include "comm/topics.hpp"
#include "robot/convert.hpp"
#include "robot/robot_node.hpp"

namespace twr::robot {

void RobotNode::write_status(const protocol::Status& st) {
  twr::TrackerStatus s;
  to_idl(st, s);
  const guard::DropCounts drops =
      guard::DropCounts::merged(target_guard_.drops(), own_guard_.drops());
  // merged() keeps the own topic's last drop when it has any.
  const bool own_last = own_guard_.drops().total > 0 || target_guard_.drops().total == 0;
  const std::optional<std::uint32_t> target = loop_.target();
  const std::string topic = config_.state_batch   ? comm::state_batch_topic()
                            : own_last || !target ? comm::state_topic(config_.loop.id)
                                                  : comm::state_topic(*target);
  guard::to_idl(drops, topic.c_str(), s.state_drops());
  s.claim_ns(claim_ns_);
  s.pid(pid_);
  status_writer_.write(s);
}

}  // namespace twr::robot
