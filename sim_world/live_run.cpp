#include "sim_world/live_run.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "comm/clock.hpp"

namespace twr::sim {
namespace {

using protocol::Action;

std::int64_t to_ns(double s) { return static_cast<std::int64_t>(std::llround(s * 1e9)); }

LiveConfig checked(LiveConfig c, bool lockstep) {
  if (c.robots.empty()) throw std::invalid_argument("the world has no robots");
  if (!lockstep) {
    if (!(c.rate_hz > 0.0) || !std::isfinite(c.rate_hz)) {
      throw std::invalid_argument("rate must be finite and > 0 Hz (got " +
                                  std::to_string(c.rate_hz) + ")");
    }
    c.dt = 1.0 / c.rate_hz;
  }
  return c;
}

std::vector<RobotBody> bodies(const LiveConfig& c) {
  std::vector<RobotBody> b;
  for (const ScenarioRobot& r : c.robots) b.push_back({r.id, r.start, c.limits});
  return b;
}

std::string label(const ScenarioRobot& r) {
  return r.target < 0
             ? "robot " + std::to_string(r.id) + " (leader)"
             : "robot " + std::to_string(r.id) + " (follower of " + std::to_string(r.target) + ")";
}

protocol::WorldLoopConfig loop_config(const LiveConfig& c, bool lockstep) {
  protocol::WorldLoopConfig w;
  w.robots = c.robots.size();
  for (const ScenarioRobot& r : c.robots) w.labels.push_back(label(r));
  w.lockstep = lockstep;
  w.steps = c.steps;
  w.dt = c.dt;
  w.resend_ns = to_ns(c.resend_period_s);
  w.silence_ns = to_ns(c.silence_timeout_s);
  w.cmd_timeout_ns = to_ns(c.cmd_timeout_s);
  w.takeover_ns = to_ns(c.cmd_timeout_s);  // another writer takes over a robot silent that long
  w.remove_after_ns = to_ns(c.remove_after_s);
  return w;
}

protocol::Mode mode(twr::CommandMode m) {
  switch (m) {
    case twr::TRACK:
      return protocol::Mode::kTrack;
    case twr::HOLD:
      return protocol::Mode::kHold;
    default:
      return protocol::Mode::kBrake;  // BRAKE (the field checks dropped anything else)
  }
}

}  // namespace

LiveRun::LiveRun(const LiveConfig& config, bool lockstep)
    : c_(checked(config, lockstep)),
      lockstep_(lockstep),
      world_(bodies(c_), c_.dt),
      loop_(loop_config(c_, lockstep)) {
  applied_.resize(c_.robots.size());
  errors_.resize(c_.robots.size());
  status_.robots().resize(c_.robots.size());
  proximity_ = {std::numeric_limits<double>::infinity(), 0.0, -1, -1};
  link_ = std::make_unique<WorldLink>(
      c_, lockstep,
      [this](std::size_t i, const twr::VelocityCommand& cmd, std::uint64_t writer, std::int64_t t) {
        on_command(i, cmd, writer, t);
      });
}

LiveRun::~LiveRun() { link_.reset(); }  // no command callback after this

bool LiveRun::discover() {
  link_->publish_roster(twr::RUN_STARTING, "");
  if (!link_->wait_for_discovery()) return false;
  link_->publish_roster(twr::RUN_ACTIVE, "");
  return true;
}

void LiveRun::start() {
  std::lock_guard lock(mutex_);
  const std::int64_t now = comm::monotonic_ns();
  t0_ = now;
  next_progress_ = now + 2'000'000'000;
  execute_locked(loop_.start(now), now);
}

void LiveRun::on_command(std::size_t i, const twr::VelocityCommand& cmd, std::uint64_t writer,
                         std::int64_t now) {
  protocol::Command c;
  c.robot = i;
  c.writer = writer;
  c.seq = cmd.seq();
  c.state_seq = cmd.state_seq();
  c.mode = mode(cmd.mode());
  c.u = cmd.u();
  c.r = cmd.r();
  if (cmd.has_error()) c.error = core::PostureError{cmd.x_e(), cmd.y_e(), cmd.psi_e()};
  c.received_ns = now;
  std::lock_guard lock(mutex_);
  const auto& actions = loop_.on_command(c);
  switch (loop_.verdict()) {
    case protocol::Verdict::kAnswer:
      loop_hist_.add(static_cast<double>(now - cmd.state_stamp_ns()) * 1e-3);
      if (const auto& [k, ns] = step_written_[c.state_seq % kStepRing]; k == c.state_seq && ns > 0)
        step_hist_.add(static_cast<double>(now - ns) * 1e-3);
      [[fallthrough]];
    case protocol::Verdict::kKept:
      cmd_hop_.add(static_cast<double>(now - cmd.stamp_ns()) * 1e-3);
      break;
    case protocol::Verdict::kDropped:
      // A writer's seq went back, another writer's is behind the robot's, or it answered
      // a state this world has not published.
      link_->count_rule_drop(i,
                             loop_.drop() == protocol::Drop::kSeqRepeated ? twr::DROP_SEQ_REPEATED
                             : loop_.drop() == protocol::Drop::kSeqBackwards
                                 ? twr::DROP_SEQ_BACKWARDS
                                 : twr::DROP_OUT_OF_LIMITS,
                             cmd.seq());
      break;
    case protocol::Verdict::kIgnored:
      break;
  }
  execute_locked(actions, now);
}

void LiveRun::tick() {
  std::lock_guard lock(mutex_);
  const std::int64_t now = comm::monotonic_ns();
  execute_locked(stop_requested() ? loop_.stop(now) : loop_.tick(now), now);
  if (c_.progress && now > next_progress_) progress_locked(now);
}

bool LiveRun::wait(std::chrono::nanoseconds period) {
  std::unique_lock lock(mutex_);
  return !cv_.wait_for(lock, period, [&] { return ended_; });
}

bool LiveRun::ended() {
  std::lock_guard lock(mutex_);
  return ended_;
}

std::int64_t LiveRun::next_deadline() {
  std::lock_guard lock(mutex_);
  return loop_.next_deadline();
}

void LiveRun::execute_locked(const std::vector<Action>& actions, std::int64_t now) {
  for (const Action& a : actions) {
    switch (a.kind) {
      case Action::kPublishStates:
        present_.clear();
        for (std::size_t i = 0; i < c_.robots.size(); ++i) {
          if (!link_->removed(i)) present_.push_back(world_.states()[i]);
        }
        track_proximity(present_, world_.time(), proximity_);
        step_written_[a.k % kStepRing] = {a.k, comm::monotonic_ns()};
        link_->publish_states(world_, a.k);
        break;
      case Action::kResend:
        link_->republish_states();
        break;
      case Action::kRecord:
        record_locked();
        last_recorded_ = a.k;
        break;
      case Action::kStep:
        for (std::size_t i = 0; i < applied_.size(); ++i) applied_[i] = loop_.plan()[i].velocity;
        world_.step(applied_);
        break;
      case Action::kBrake:
        break;  // the plan brakes it; the recording and the status show it
      case Action::kRemove:
        link_->remove_robot(a.robot, twr::RUN_ACTIVE);  // publishes the roster
        std::fprintf(stderr, "twr-sim: %s left the world: no command for %.1f s\n",
                     link_->robot_label(a.robot).c_str(), c_.remove_after_s);
        break;
      case Action::kPublishRoster:
        break;  // remove_robot published it
      case Action::kPublishStatus:
        publish_status_locked(now);
        break;
      case Action::kWriters:
        max_writers_ = std::max(max_writers_, a.count);
        std::fprintf(stderr,
                     "twr-sim: %s: %zu writers on %s (%d matched): one robot's commands, more than "
                     "one writer\n",
                     link_->robot_label(a.robot).c_str(), a.count,
                     link_->cmd_topic(a.robot).c_str(), link_->cmd_writers(a.robot));
        break;
      case Action::kEnd:
        ended_ = true;
        end_code_ = a.code;
        end_why_ = a.why;
        cv_.notify_all();
        break;
    }
  }
}

void LiveRun::record_locked() {
  const auto& plan = loop_.plan();
  for (std::size_t i = 0; i < errors_.size(); ++i) errors_[i] = plan[i].error;
  if (lockstep_) {
    link_->record(world_, errors_);
    return;
  }
  link_->record(world_, errors_, [&](std::size_t i) {
    return (plan[i].answered ? std::to_string(*plan[i].answered) : std::string()) + "," +
           (plan[i].late ? "1" : "0") + "," + (plan[i].braking ? "1" : "0");
  });
}

void LiveRun::publish_status_locked(std::int64_t now) {
  twr::WorldStatus& s = status_;
  s.seq(loop_.step());
  s.sim_time(world_.time());
  if (!lockstep_) {
    for (std::size_t i = 0; i < c_.robots.size(); ++i) {
      const protocol::RobotView& v = loop_.robot(i);
      twr::RobotLink& r = s.robots()[i];
      r.id(static_cast<std::uint32_t>(c_.robots[i].id));
      r.answered_seq(v.answered.value_or(0));
      r.late_steps(v.late_steps);
      r.braking(v.braking);
      r.cmd_age_ms(v.received_ns ? static_cast<double>(now - v.received_ns) * 1e-6 : -1.0);
      r.cmd_writers(static_cast<std::uint32_t>(v.writers));
    }
    s.rate_hz(c_.rate_hz);
    s.late_steps(loop_.late_steps());
    s.overruns(loop_.overruns());
    s.max_lateness_us(static_cast<double>(loop_.max_lateness_ns()) * 1e-3);
    s.loop_p50_us(loop_hist_.percentile(0.5));
    s.loop_p99_us(loop_hist_.percentile(0.99));
  } else {
    for (std::size_t i = 0; i < c_.robots.size(); ++i) {
      s.robots()[i].id(static_cast<std::uint32_t>(c_.robots[i].id));
      s.robots()[i].cmd_writers(static_cast<std::uint32_t>(loop_.robot(i).writers));
    }
  }
  link_->publish_world_status(s);
}

void LiveRun::progress_locked(std::int64_t now) {
  const double wall = static_cast<double>(now - t0_) * 1e-9;
  if (lockstep_) {
    const std::uint64_t k = loop_.step();
    std::fprintf(stderr, "twr-sim: step %llu%s, %.0f steps/s\n", static_cast<unsigned long long>(k),
                 c_.steps ? (" of " + std::to_string(c_.steps)).c_str() : "",
                 static_cast<double>(k) / wall);
  } else {
    std::fprintf(stderr, "twr-sim: t = %.1f s, %llu late steps, %llu overruns\n", world_.time(),
                 static_cast<unsigned long long>(loop_.late_steps()),
                 static_cast<unsigned long long>(loop_.overruns()));
  }
  next_progress_ += 2'000'000'000;
}

LiveSummary LiveRun::finish() {
  LiveSummary s;
  const bool aborted = end_code_ == protocol::EndCode::kAborted;
  {
    std::lock_guard lock(mutex_);
    const std::int64_t now = comm::monotonic_ns();
    s.wall_s = static_cast<double>(now - t0_) * 1e-9;
    publish_status_locked(now);  // the final command drops
    s.steps = last_recorded_;
    s.resends = loop_.resends();
    s.overruns = loop_.overruns();
    s.max_lateness_us = static_cast<double>(loop_.max_lateness_ns()) * 1e-3;
    s.braking_steps = loop_.braking_steps();
    s.late_steps = lockstep_ ? 0 : loop_.late_steps();
    if (!lockstep_) {
      for (std::size_t i = 0; i < c_.robots.size(); ++i)
        s.late_per_robot.push_back(loop_.robot(i).late_steps);
    }
    s.loop = percentiles(loop_hist_);
    s.cmd_hop = percentiles(cmd_hop_);
    s.step_loop = percentiles(step_hist_);
    s.proximity = proximity_;
    s.max_cmd_writers = max_writers_;
  }
  s.interrupted = end_code_ == protocol::EndCode::kStopped;
  s.cmd_drops = link_->command_drops();
  s.collision = s.proximity.min_distance < 2.0 * c_.robot_radius;
  link_->publish_roster(aborted ? twr::RUN_ABORTED : twr::RUN_FINISHED,
                        aborted ? end_why_ : (s.interrupted ? "stopped by a signal" : "finished"));
  s.record_error = link_->finish();
  if (aborted) throw std::runtime_error(end_why_);
  return s;
}

}  // namespace twr::sim
