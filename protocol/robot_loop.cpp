#include "protocol/robot_loop.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace twr::protocol {

namespace {

constexpr std::int64_t kTickPeriodNs = 50'000'000;  // timeouts and holds are looked at this often

std::string number_text(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

double seconds(std::int64_t ns) { return static_cast<double>(ns) * 1e-9; }

}  // namespace

const char* phase_name(Phase phase) noexcept {
  switch (phase) {
    case Phase::kWaiting:
      return "waiting";
    case Phase::kTracking:
      return "tracking";
    case Phase::kHolding:
      return "holding";
    case Phase::kStopped:
      return "stopped";
    case Phase::kDone:
      return "done";
  }
  return "?";
}

RobotLoop::RobotLoop(LoopConfig config, Hooks hooks, std::int64_t now_ns)
    : config_(std::move(config)), hooks_(std::move(hooks)), start_ns_(now_ns) {
  if (!(config_.rate_hz == 0.0 || config_.rate_hz >= 0.1) || !std::isfinite(config_.rate_hz)) {
    throw std::invalid_argument("control rate must be 0 or >= 0.1 Hz (got " +
                                number_text(config_.rate_hz) + ")");
  }
  if (config_.rate_hz > 0.0) {
    period_ns_ = static_cast<std::int64_t>(std::llround(1e9 / config_.rate_hz));
    next_control_ns_ = now_ns + period_ns_;
  }
}

std::string RobotLoop::name_prefix() const { return config_.process_name + ": "; }

Actions RobotLoop::start(std::int64_t now_ns) {
  now_ = now_ns;
  Actions out;
  refresh_status(now_ns, out);
  return out;
}

std::int64_t RobotLoop::next_tick_ns(std::int64_t now_ns) const noexcept {
  std::int64_t next = now_ns + kTickPeriodNs;
  if (period_ns_ > 0) next = std::min(next, next_control_ns_);
  return next;
}

Actions RobotLoop::on_state(bool own, const State& state, std::int64_t now) {
  now_ = now;
  Actions out;
  if (phase_ == Phase::kDone || !accepts_states()) return out;
  std::optional<State>& slot = own ? own_ : target_;
  if (slot && state.seq < slot->seq) return out;  // an older step: nothing acts on it
  last_state_ns_ = now;
  got_state_ = true;
  if (phase_ == Phase::kHolding && target_lost_.empty())
    phase_ = phase_after_hold_;  // a world again
  const bool newer = !slot || state.seq > slot->seq;
  if (own && newer) {
    hop_.add(static_cast<double>(now - state.stamp_ns) * 1e-3);
    if (last_own_arrival_ns_ != 0)
      interarrival_.add(static_cast<double>(now - last_own_arrival_ns_) * 1e-3);
    last_own_arrival_ns_ = now;
  }
  if (newer) {
    slot = state;
    if (hooks_.input) hooks_.input(own, state, StepClock{lockstep_.value_or(false), now});
  }
  if (period_ns_ == 0) answer(own && !newer, now, out);  // a repeated own state asks again
  check(now, out);
  return out;
}

Actions RobotLoop::on_dropped(std::int64_t now) {
  now_ = now;
  Actions out;
  if (phase_ == Phase::kDone) return out;
  ++drops_;
  check(now, out);
  return out;
}

void RobotLoop::answer(bool resend, std::int64_t now, Actions& out) {
  if (!own_ || (config_.target && (!target_ || target_->seq != own_->seq))) return;
  const std::uint64_t k = own_->seq;
  if (answered_ && k < *answered_) return;
  if (answered_ && k == *answered_) {
    if (resend && own_->sim_time < config_.silent_after_s) out.commands.push_back(last_command_);
    return;
  }
  compute(now, out);
}

void RobotLoop::compute(std::int64_t now, Actions& out) {
  Decision d = hooks_.control(*own_, config_.target ? &*target_ : nullptr,
                              StepClock{lockstep_.value_or(false), now});
  if (phase_ == Phase::kStopped) {  // the tracker follows along, the robot does not
    d.command.u = 0.0;
    d.command.r = 0.0;
    d.command.mode = Mode::kHold;
  }
  Command& cmd = d.command;
  cmd.id = config_.id;
  cmd.seq = commands_sent_;
  cmd.state_seq = own_->seq;
  cmd.state_stamp_ns = own_->stamp_ns;
  cmd.stamp_ns = now;
  if (own_->sim_time < config_.silent_after_s) out.commands.push_back(cmd);
  ++commands_sent_;
  answered_ = own_->seq;
  last_command_ = cmd;
  loop_sum_us_ += d.compute_us;
  loop_max_us_ = std::max(loop_max_us_, d.compute_us);
  if (phase_ == Phase::kWaiting) phase_ = Phase::kTracking;
  publish_status(d, now, out);
}

void RobotLoop::publish_status(const Decision& d, std::int64_t now, Actions& out) {
  const auto tick = static_cast<std::int64_t>(std::floor(own_->sim_time * kStatusRateHz + 1e-9));
  if (tick == last_status_tick_) return;
  last_status_tick_ = tick;
  Status& s = last_status_;
  fill_status(s);
  s.state_seq = own_->seq;
  s.sim_time = own_->sim_time;
  s.x_e = d.command.x_e;
  s.y_e = d.command.y_e;
  s.psi_e = d.command.psi_e;
  s.gap = d.gap;
  s.spacing_l2 = d.spacing_l2;
  s.inputs_dropped = d.inputs_dropped;
  s.held_steps = d.held_steps;
  s.safety_binds = d.safety_binds;
  s.safety_bound = d.safety_bound;
  s.input_age_ms = d.input_age_s * 1e3;
  s.health = d.command.mode == Mode::kTrack ? Health::kOk : Health::kNoCommand;
  s.detail.clear();
  if (phase_ == Phase::kStopped) {
    s.health = Health::kWaiting;
    s.detail = "stopped: the world restarted; SIGUSR1 resumes";
  }
  out.status = s;
  last_status_write_ns_ = now;
}

void RobotLoop::fill_status(Status& s) const {
  s.id = config_.id;
  s.target = config_.target ? static_cast<std::int32_t>(*config_.target) : -1;
  s.controller = config_.controller.substr(0, 31);
  s.commands_sent = commands_sent_;
  s.loop_mean_us = commands_sent_ ? loop_sum_us_ / static_cast<double>(commands_sent_) : 0.0;
  s.loop_max_us = loop_max_us_;
  s.hop_p50_us = hop_.percentile(0.5);
  s.hop_p99_us = hop_.percentile(0.99);
  s.hop_max_us = hop_.max();
  s.jitter_us = interarrival_.stddev();
  s.jitter_p99_p50_us = interarrival_.percentile(0.99) - interarrival_.percentile(0.5);
  s.claim_key = config_.claim_key;
  s.claim_settled = claim_settled(now_);
}

void RobotLoop::refresh_status(std::int64_t now, Actions& out) {
  Status& s = last_status_;
  if (commands_sent_ == 0) {
    // Waiting: what for, every kWaitingStatusPeriodNs and on each drop.
    if (drops_ == drops_reported_ && last_status_write_ns_ &&
        now - *last_status_write_ns_ < kWaitingStatusPeriodNs && s.health == Health::kWaiting) {
      return;
    }
    fill_status(s);
    s.health = Health::kWaiting;
    if (!got_state_ && roster_epoch_ == 0) {
      s.detail = "waiting for the world";
    } else if (config_.target && !target_) {
      s.detail = "waiting for target " + std::to_string(*config_.target);
    } else if (!own_) {
      s.detail = "waiting for its own state";
    } else {
      s.detail = "waiting for the world to step";
    }
  } else {
    if (drops_ == drops_reported_) return;
    fill_status(s);
  }
  drops_reported_ = drops_;
  out.status = s;
  last_status_write_ns_ = now;
}

void RobotLoop::check(std::int64_t now, Actions& out) {
  if (phase_ == Phase::kDone) return;
  if (claim_lost_) return finish(*claim_lost_, out);
  if (roster_error_) return finish(*roster_error_, out);
  if (retarget_to_) {
    const std::uint32_t old = config_.target.value_or(0);
    config_.target = *retarget_to_;
    target_.reset();
    if (hooks_.new_run) hooks_.new_run();
    out.notes.push_back("target " + std::to_string(old) + " left the world: now tracking " +
                        std::to_string(*retarget_to_));
    out.retarget = *retarget_to_;
    retarget_to_.reset();
  }
  if (!target_lost_.empty()) hold(target_lost_, now, out);
  refresh_status(now, out);
  if (roster_end_) {
    if (roster_end_->code == 2)
      out.notes.push_back("the world aborted the run: " + roster_end_->why);
    return finish(*roster_end_, out);
  }
  if (!got_state_ && seconds(now - start_ns_) > config_.start_timeout_s) {
    return finish(Exit{Exit::Kind::kError, 1,
                       "no state from the world on domain " + std::to_string(config_.domain) +
                           " within " + number_text(config_.start_timeout_s) +
                           " s (is twr-sim running with this robot in its roster?)"},
                  out);
  }
  if (!got_state_ || !last_state_ns_) return;
  const double silent_s = seconds(now - *last_state_ns_);
  if (config_.world_lost == LoopConfig::WorldLost::kExit && silent_s > config_.silence_timeout_s) {
    return finish(Exit{Exit::Kind::kError, 1,
                       "the world went silent: no state for " +
                           number_text(config_.silence_timeout_s) + " s"},
                  out);
  }
  if (config_.world_lost == LoopConfig::WorldLost::kHold && silent_s > config_.stale_after_s) {
    hold("no state from the world for " + number_text(std::floor(silent_s * 10.0) / 10.0) +
             " s: holding (zero command) until a world runs",
         now, out);
  }
}

void RobotLoop::hold(const std::string& why, std::int64_t now, Actions& out) {
  if (phase_ != Phase::kHolding) {
    if (hold_announced_ != why) {
      out.notes.push_back(why);
      hold_announced_ = why;
    }
    phase_after_hold_ = phase_;
    phase_ = Phase::kHolding;
  }
  if (last_hold_write_ns_ && now - *last_hold_write_ns_ < kHoldWritePeriodNs) return;
  last_hold_write_ns_ = now;
  write_hold(now, out);  // what a world that comes back first applies
  Status& s = last_status_;
  fill_status(s);
  s.health = Health::kStaleInput;
  s.detail = why.substr(0, 127);
  out.status = s;
  last_status_write_ns_ = now;
}

void RobotLoop::write_hold(std::int64_t now, Actions& out) {
  Command cmd;  // zero, HOLD (it answers no state)
  cmd.id = config_.id;
  cmd.seq = commands_sent_++;
  cmd.mode = Mode::kHold;
  cmd.stamp_ns = now;
  out.commands.push_back(cmd);
  out.commands.push_back(
      cmd);  // best-effort: once more (the same sample is a repeat, not an error)
}

void RobotLoop::finish(Exit exit, Actions& out) {
  phase_ = Phase::kDone;
  out.exit = std::move(exit);
}

Actions RobotLoop::tick(std::int64_t now) {
  now_ = now;
  Actions out;
  if (phase_ == Phase::kDone) return out;
  if (period_ns_ > 0 && now >= next_control_ns_) {
    next_control_ns_ += period_ns_;
    // The newest states, whatever their steps; only when the world has moved on.
    if (own_ && (!config_.target || target_) && (!answered_ || own_->seq > *answered_) &&
        accepts_states()) {
      compute(now, out);
    }
  }
  check(now, out);
  return out;
}

Actions RobotLoop::on_stop(int signal, std::int64_t now) {
  now_ = now;
  Actions out;
  if (phase_ == Phase::kDone) return out;
  write_hold(now, out);  // the last word: the world stops the robot now, not at its timeout
  finish(Exit{Exit::Kind::kEnd, 128 + signal, "stopped by signal " + std::to_string(signal)}, out);
  return out;
}

Actions RobotLoop::on_resume(std::int64_t now) {
  now_ = now;
  Actions out;
  const Phase after = commands_sent_ > 0 ? Phase::kTracking : Phase::kWaiting;
  if (phase_ == Phase::kStopped) {
    phase_ = after;
  } else if (phase_ == Phase::kHolding && phase_after_hold_ == Phase::kStopped) {
    phase_after_hold_ = after;
  } else {
    return out;
  }
  out.notes.push_back("told to resume");
  return out;
}

}  // namespace twr::protocol
