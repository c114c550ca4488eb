// RobotNode's status topic: what the node publishes about itself (split from
// robot_node.cpp).

#include <cmath>

#include "comm/topics.hpp"
#include "robot/robot_node.hpp"

namespace twr::robot {

using Clock = std::chrono::steady_clock;

void RobotNode::publish_status(const twr::RobotState& own, const Decision& d) {
  // 10 Hz of simulation time.
  const auto tick = static_cast<std::int64_t>(std::floor(own.sim_time() * 10.0 + 1e-9));
  if (tick == last_status_tick_) return;
  last_status_tick_ = tick;
  twr::TrackerStatus& s = last_status_;
  fill_status_locked(s);
  s.state_seq(own.seq());
  s.sim_time(own.sim_time());
  s.x_e(d.command.x_e());
  s.y_e(d.command.y_e());
  s.psi_e(d.command.psi_e());
  s.gap(d.gap);
  s.spacing_l2(d.spacing_l2);
  s.inputs_dropped(d.inputs_dropped);
  s.held_steps(d.held_steps);
  s.safety_binds(d.safety_binds);
  s.safety_bound(d.safety_bound);
  s.input_age_ms(d.input_age_s * 1e3);
  s.health(d.command.mode() == twr::TRACK ? twr::OK : twr::NO_COMMAND);
  s.detail("");
  if (stopped_) {
    s.health(twr::WAITING);
    s.detail("stopped: the world restarted; SIGUSR1 resumes");
  }
  status_writer_.write(s);
  last_status_write_ = Clock::now();
}

void RobotNode::fill_status_locked(twr::TrackerStatus& s) const {
  s.id(config_.id);
  s.target(config_.target ? static_cast<std::int32_t>(*config_.target) : -1);
  s.controller(config_.controller.substr(0, 31));
  s.commands_sent(commands_sent_);
  s.loop_mean_us(commands_sent_ ? loop_sum_us_ / static_cast<double>(commands_sent_) : 0.0);
  s.loop_max_us(loop_max_us_);
  s.hop_p50_us(hop_.percentile(0.5));
  s.hop_p99_us(hop_.percentile(0.99));
  s.hop_max_us(hop_.max());
  s.jitter_us(interarrival_.stddev());
  s.jitter_p99_p50_us(interarrival_.percentile(0.99) - interarrival_.percentile(0.5));
  const guard::DropCounts drops =
      guard::DropCounts::merged(target_guard_.drops(), own_guard_.drops());
  // merged() keeps the own topic's last drop when it has any.
  const bool own_last = own_guard_.drops().total > 0 || target_guard_.drops().total == 0;
  const std::string topic = own_last || !config_.target ? comm::state_topic(config_.id)
                                                        : comm::state_topic(*config_.target);
  guard::to_idl(drops, topic.c_str(), s.state_drops());
  s.claim_ns(claim_ns_);
  s.pid(pid_);
}

void RobotNode::refresh_status_locked() {
  const guard::DropCounts& a = own_guard_.drops();
  const guard::DropCounts& b = target_guard_.drops();
  const std::uint64_t drops = a.total + b.total;
  twr::TrackerStatus& s = last_status_;
  if (commands_sent_ == 0) {
    // Waiting: what for, every half second and on each drop.
    if (drops == drops_reported_ &&
        Clock::now() - last_status_write_ < std::chrono::milliseconds(500) &&
        s.health() == twr::WAITING) {
      return;
    }
    fill_status_locked(s);
    s.health(twr::WAITING);
    if (!got_state_ && roster_epoch_ == 0) {
      s.detail("waiting for the world");
    } else if (config_.target && !target_) {
      s.detail("waiting for target " + std::to_string(*config_.target));
    } else if (!own_) {
      s.detail("waiting for its own state");
    } else {
      s.detail("waiting for the world to step");
    }
  } else {
    if (drops == drops_reported_) return;
    fill_status_locked(s);
  }
  drops_reported_ = drops;
  status_writer_.write(s);
  last_status_write_ = Clock::now();
}

}  // namespace twr::robot
