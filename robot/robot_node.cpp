#include "robot/robot_node.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "cli/shutdown.hpp"
#include "comm/clock.hpp"
#include "comm/topics.hpp"

namespace twr::robot {

using Clock = std::chrono::steady_clock;

namespace {
// A duration for a message: "5", "0.25" (no trailing zeros).
std::string seconds(double s) {
  std::ostringstream out;
  out << s;
  return out.str();
}
}  // namespace

RobotNode::RobotNode(const NodeConfig& config, ControlFn control)
    : config_(config),
      control_(std::move(control)),
      participant_(config.domain, config.process_name, config.transport),
      cmd_writer_(participant_, comm::cmd_topic(config.id), comm::kCmdProfile),
      status_writer_(participant_, comm::status_topic(config.id), comm::kStatusProfile) {
  roster_reader_ = std::make_unique<comm::Reader<twr::Roster>>(
      participant_, comm::roster_topic(), comm::kRosterProfile, comm::ReaderOptions{},
      [this](const twr::Roster& r) { on_roster(r); });
  own_reader_ = std::make_unique<comm::Reader<twr::RobotState>>(
      participant_, comm::state_topic(config.id), comm::kStateProfile, comm::ReaderOptions{},
      [this](const twr::RobotState& s) { on_state(true, s); });
  if (config.target) {
    target_reader_ = std::make_unique<comm::Reader<twr::RobotState>>(
        participant_, comm::state_topic(*config.target), comm::kStateProfile,
        comm::ReaderOptions{}, [this](const twr::RobotState& s) { on_state(false, s); });
  }
}

RobotNode::~RobotNode() {
  // Stop the callbacks before the state they use goes away.
  target_reader_.reset();
  own_reader_.reset();
  roster_reader_.reset();
}

void RobotNode::on_roster(const twr::Roster& roster) {
  std::lock_guard lock(mutex_);
  bool listed = false;
  for (const twr::RosterEntry& e : roster.robots()) {
    if (e.id() != config_.id) continue;
    listed = true;
    const std::int32_t want = config_.target ? static_cast<std::int32_t>(*config_.target) : -1;
    if (e.target() != want) {
      roster_error_ = "the world's roster has robot " + std::to_string(config_.id) +
                      " tracking " + std::to_string(e.target()) + ", this process tracks " +
                      std::to_string(want);
    }
  }
  if (!listed) {
    roster_error_ = "robot " + std::to_string(config_.id) + " is not in the world's roster";
  }
  if (roster.state() == twr::RUN_FINISHED) run_end_ = 0;
  if (roster.state() == twr::RUN_ABORTED) run_end_ = 2;
  end_detail_ = roster.detail();
  cv_.notify_all();
}

void RobotNode::on_state(bool own, const twr::RobotState& state) {
  std::lock_guard lock(mutex_);
  last_state_ = Clock::now();
  got_state_ = true;
  auto& slot = own ? own_ : target_;
  if (!slot || state.seq() >= slot->seq()) slot = state;
  if (!own_ || (config_.target && (!target_ || target_->seq() != own_->seq()))) return;
  const std::uint64_t k = own_->seq();
  if (answered_ && k < *answered_) return;
  if (answered_ && k == *answered_) {  // the world re-sent state k: our answer was lost
    if (own) cmd_writer_.write(last_command_);
    return;
  }
  const std::int64_t t0 = comm::monotonic_ns();
  Decision d = control_(*own_, config_.target ? &*target_ : nullptr);
  const double loop_us = static_cast<double>(comm::monotonic_ns() - t0) * 1e-3;
  twr::VelocityCommand& cmd = d.command;
  cmd.id(config_.id);
  cmd.seq(commands_sent_);
  cmd.state_seq(k);
  cmd.state_stamp_ns(own_->stamp_ns());
  cmd.stamp_ns(comm::monotonic_ns());
  cmd_writer_.write(cmd);
  ++commands_sent_;
  answered_ = k;
  last_command_ = cmd;
  loop_sum_us_ += loop_us;
  loop_max_us_ = std::max(loop_max_us_, loop_us);
  publish_status(*own_, d);
}

void RobotNode::publish_status(const twr::RobotState& own, const Decision& d) {
  // 10 Hz of simulation time.
  const auto tick = static_cast<std::int64_t>(std::floor(own.sim_time() * 10.0 + 1e-9));
  if (tick == last_status_tick_) return;
  last_status_tick_ = tick;
  twr::TrackerStatus s;
  s.id(config_.id);
  s.target(config_.target ? static_cast<std::int32_t>(*config_.target) : -1);
  s.state_seq(own.seq());
  s.sim_time(own.sim_time());
  s.x_e(d.command.x_e());
  s.y_e(d.command.y_e());
  s.psi_e(d.command.psi_e());
  s.gap(d.gap);
  s.controller(config_.controller.substr(0, 31));
  s.commands_sent(commands_sent_);
  s.loop_mean_us(commands_sent_ ? loop_sum_us_ / static_cast<double>(commands_sent_) : 0.0);
  s.loop_max_us(loop_max_us_);
  s.health(d.command.mode() == twr::TRACK ? twr::OK : twr::NO_COMMAND);
  status_writer_.write(s);
}

int RobotNode::run() {
  const auto started = Clock::now();
  std::unique_lock lock(mutex_);
  for (;;) {
    cv_.wait_for(lock, std::chrono::milliseconds(50));
    if (!roster_error_.empty()) throw std::runtime_error(roster_error_);
    if (run_end_ >= 0) {
      if (run_end_ == 2) {
        std::fprintf(stderr, "%s: the world aborted the run: %s\n", config_.process_name.c_str(),
                     end_detail_.c_str());
      }
      lock.unlock();
      status_writer_.wait_for_acknowledgments(std::chrono::milliseconds(500));
      return run_end_;
    }
    if (cli::shutdown_requested()) return 128 + cli::shutdown_signal();
    const auto now = Clock::now();
    if (!got_state_ && now - started > std::chrono::duration<double>(config_.start_timeout_s)) {
      throw std::runtime_error("no state from the world on domain " +
                               std::to_string(config_.domain) + " within " +
                               seconds(config_.start_timeout_s) +
                               " s (is twr-sim running with this robot in its roster?)");
    }
    if (got_state_ &&
        now - last_state_ > std::chrono::duration<double>(config_.silence_timeout_s)) {
      throw std::runtime_error("the world went silent: no state for " +
                               seconds(config_.silence_timeout_s) + " s");
    }
  }
}

}  // namespace twr::robot
