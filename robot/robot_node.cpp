#include "robot/robot_node.hpp"

#include <time.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "cli/shutdown.hpp"
#include "cli/text.hpp"
#include "comm/clock.hpp"
#include "comm/topics.hpp"

namespace twr::robot {

using Clock = std::chrono::steady_clock;

namespace {

guard::StateLimits state_limits(const comm::Transport& t, double max_wheel_speed,
                                double track_width) {
  guard::StateLimits l;
  l.max_wheel_speed = max_wheel_speed;
  l.track_width = track_width;
  // CLOCK_MONOTONIC stamps compare only between processes of one host.
  l.check_stamps = t.kind != comm::TransportKind::kUdpInterface;
  return l;
}

// "twr-follower (pid 1234)": the other process, from /proc (same host).
std::string process_text(std::uint32_t pid) {
  std::string name;
  std::getline(std::ifstream("/proc/" + std::to_string(pid) + "/comm"), name);
  return (name.empty() ? std::string("process") : name) + " (pid " + std::to_string(pid) + ")";
}

}  // namespace

RobotNode::RobotNode(const NodeConfig& config, ControlFn control, InputFn on_input, NewRunFn on_new_run)
    : config_(config),
      control_(std::move(control)),
      on_input_(std::move(on_input)),
      on_new_run_(std::move(on_new_run)),
      participant_(config.domain, config.process_name, config.transport),
      cmd_writer_(participant_, comm::cmd_topic(config.id), comm::kCmdProfile),
      status_writer_(participant_, comm::status_topic(config.id), comm::kStatusProfile),
      own_guard_(config.id, state_limits(config.transport, INFINITY, 0.3)),
      target_guard_(config.target.value_or(0), state_limits(config.transport, INFINITY, 0.3)),
      last_status_write_(Clock::now()),
      claim_ns_(comm::monotonic_ns()),
      pid_(static_cast<std::uint32_t>(getpid())) {
  if (!(config.rate_hz == 0.0 || config.rate_hz >= 0.1) || !std::isfinite(config.rate_hz)) {
    throw std::invalid_argument("control rate must be 0 or >= 0.1 Hz (got " + cli::number_text(config.rate_hz) + ")");
  }
  claim_reader_ = std::make_unique<comm::Reader<twr::TrackerStatus>>(
      participant_, comm::status_topic(config.id), comm::kStatusProfile, comm::ReaderOptions{},
      [this](const twr::TrackerStatus& s) { on_claim(s); });
  {
    std::lock_guard lock(mutex_);
    refresh_status_locked();  // the claim, and "waiting for the world"
  }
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
  // The node's own thread last: if creating a reader threw, no joinable thread is left
  // behind to terminate the process.
  if (config.rate_hz > 0.0) {
    thread_ = std::thread([this] { timer_loop(); });
  } else if (config.executor == Executor::kThread) {
    thread_ = std::thread([this] { worker_loop(); });
  }
}

RobotNode::~RobotNode() {
  // Stop the callbacks before the state they use goes away, then the node's thread.
  target_reader_.reset();
  own_reader_.reset();
  roster_reader_.reset();
  claim_reader_.reset();
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  work_cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void RobotNode::on_roster(const twr::Roster& roster) {
  std::lock_guard lock(mutex_);
  // The world's wheel limits bound the states it sends; a new run starts at seq 0.
  const guard::StateLimits limits =
      state_limits(config_.transport, roster.max_wheel_speed(), roster.track_width());
  own_guard_.set_limits(limits);
  target_guard_.set_limits(limits);
  if (roster.epoch() != roster_epoch_) {
    const bool another_run = roster_epoch_ != 0 && (got_state_ || holding_);
    roster_epoch_ = roster.epoch();
    own_guard_.reset();
    target_guard_.reset();
    if (another_run) {
      // A new world: its steps start again at 0 and its robots at their start poses.
      own_.reset();
      target_.reset();
      answered_.reset();
      last_status_tick_ = -1;
      if (on_new_run_) on_new_run_();
      stopped_ = !config_.resume_on_new_world;
      resume_seen_ = cli::resume_requests();
      holding_ = false;
      last_state_ = Clock::now();  // the new world's states are on their way
      std::fprintf(stderr, "%s: a new world run (epoch %llu): %s\n", config_.process_name.c_str(),
                   static_cast<unsigned long long>(roster_epoch_),
                   stopped_ ? "staying stopped until SIGUSR1" : "resuming");
    }
  }
  bool listed = false;
  for (const twr::RosterEntry& e : roster.robots()) {
    if (e.id() != config_.id) continue;
    listed = true;
    const std::int32_t want = config_.target ? static_cast<std::int32_t>(*config_.target) : -1;
    bool target_listed = false;
    for (const twr::RosterEntry& t : roster.robots()) target_listed = target_listed || t.id() == static_cast<std::uint32_t>(want);
    if (e.target() != want && want >= 0 && !target_listed && target_lost_.empty() && !retarget_to_) {
      // The target left the world; the roster names the robot it tracked.
      if (config_.retarget_on_lost && e.target() >= 0) {
        retarget_to_ = static_cast<std::uint32_t>(e.target());
      } else {
        target_lost_ = "target " + std::to_string(want) + " left the world: holding (zero command)";
      }
    } else if (e.target() != want && !(want >= 0 && !target_listed)) {
      roster_error_ = "the world's roster has robot " + std::to_string(config_.id) +
                      " tracking " + std::to_string(e.target()) + ", this process tracks " +
                      std::to_string(want);
    }
  }
  if (!listed) {
    roster_error_ = "robot " + std::to_string(config_.id) + " is not in the world's roster";
  }
  lockstep_ = roster.lockstep();
  if (roster.state() == twr::RUN_FINISHED) run_end_ = 0;
  if (roster.state() == twr::RUN_ABORTED) run_end_ = 2;
  end_detail_ = roster.detail();
  cv_.notify_all();
}

void RobotNode::on_claim(const twr::TrackerStatus& other) {
  // Not mutex_: the node's own status writes (made with mutex_ held) come back here on
  // the writing thread.
  std::lock_guard lock(claim_mutex_);
  if (other.pid() == pid_ && other.claim_ns() == claim_ns_) return;  // this node's own
  const bool earlier =
      other.claim_ns() < claim_ns_ || (other.claim_ns() == claim_ns_ && other.pid() < pid_);
  if (!earlier || !claim_lost_.empty()) return;
  const double ahead_s = static_cast<double>(claim_ns_ - other.claim_ns()) * 1e-9;
  claim_lost_ = "robot id " + std::to_string(config_.id) + " is already taken by " +
                process_text(other.pid()) + ", started " + cli::number_text(ahead_s) +
                " s before this one; this process does not start";
  cv_.notify_all();
}

std::string RobotNode::claim_lost() const {
  std::lock_guard lock(claim_mutex_);
  return claim_lost_;
}

void RobotNode::on_state(bool own, const twr::RobotState& state) {
  std::lock_guard lock(mutex_);
  // Not even checked until the world's mode is known: the lockstep world re-sends it (a
  // state the guard had remembered would come back as a repeat and never be acted on).
  if (config_.wait_for_roster && !lockstep_) return;
  guard::StateGuard& guard = own ? own_guard_ : target_guard_;
  const guard::Verdict verdict = guard.check(state, comm::monotonic_ns());
  if (verdict.kind == guard::Verdict::kDrop) return;  // counted; nothing acts on it
  last_state_ = Clock::now();
  got_state_ = true;
  holding_ = false;
  auto& slot = own ? own_ : target_;
  const bool newer = verdict.kind == guard::Verdict::kNew;
  const std::int64_t now = comm::monotonic_ns();
  if (own && newer) {
    hop_.add(static_cast<double>(now - state.stamp_ns()) * 1e-3);
    if (last_own_arrival_ns_ != 0) interarrival_.add(static_cast<double>(now - last_own_arrival_ns_) * 1e-3);
    last_own_arrival_ns_ = now;
  }
  if (newer) slot = state;
  if (newer && on_input_) on_input_(own, state, StepClock{lockstep_.value_or(false), now});
  if (config_.rate_hz > 0.0) return;  // the timer thread runs the controller
  // A repeated own state asks for the answer again (the world lost it).
  const bool resend = own && !newer;
  if (config_.executor == Executor::kThread) {
    work_ = true;
    resend_ = resend_ || resend;
    work_cv_.notify_one();
    return;
  }
  answer_locked(resend);
}

void RobotNode::answer_locked(bool resend) {
  if (!own_ || (config_.target && (!target_ || target_->seq() != own_->seq()))) return;
  const std::uint64_t k = own_->seq();
  if (answered_ && k < *answered_) return;
  if (answered_ && k == *answered_) {
    if (resend && own_->sim_time() < config_.silent_after_s) cmd_writer_.write(last_command_);
    return;
  }
  compute_locked();
}

void RobotNode::compute_locked() {
  if (stopped_ && cli::resume_requests() != resume_seen_) {
    stopped_ = false;
    std::fprintf(stderr, "%s: told to resume\n", config_.process_name.c_str());
  }
  const std::int64_t t0 = comm::monotonic_ns();
  Decision d = control_(*own_, config_.target ? &*target_ : nullptr,
                        StepClock{lockstep_.value_or(false), t0});
  const double loop_us = static_cast<double>(comm::monotonic_ns() - t0) * 1e-3;
  if (stopped_) {  // a new world, told to stay: the tracker follows along, the robot does not
    d.command.u(0.0);
    d.command.r(0.0);
    d.command.mode(twr::HOLD);
  }
  twr::VelocityCommand& cmd = d.command;
  cmd.id(config_.id);
  cmd.seq(commands_sent_);
  cmd.state_seq(own_->seq());
  cmd.state_stamp_ns(own_->stamp_ns());
  cmd.stamp_ns(comm::monotonic_ns());
  if (own_->sim_time() < config_.silent_after_s) cmd_writer_.write(cmd);
  ++commands_sent_;
  answered_ = own_->seq();
  last_command_ = cmd;
  loop_sum_us_ += loop_us;
  loop_max_us_ = std::max(loop_max_us_, loop_us);
  publish_status(*own_, d);
}

void RobotNode::worker_loop() {
  std::unique_lock lock(mutex_);
  for (;;) {
    work_cv_.wait(lock, [this] { return work_ || stop_; });
    if (stop_) return;
    work_ = false;
    const bool resend = resend_;
    resend_ = false;
    answer_locked(resend);
  }
}

void RobotNode::timer_loop() {
  const auto period = static_cast<std::int64_t>(std::llround(1e9 / config_.rate_hz));
  std::int64_t due = comm::monotonic_ns() + period;
  std::unique_lock lock(mutex_);
  while (!stop_) {
    lock.unlock();
    timespec ts{static_cast<time_t>(due / 1'000'000'000), static_cast<long>(due % 1'000'000'000)};
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
    due += period;
    lock.lock();
    // The newest states, whatever their steps; only when the world has moved on.
    if (own_ && (!config_.target || target_) && (!answered_ || own_->seq() > *answered_) &&
        (!config_.wait_for_roster || lockstep_)) {
      compute_locked();
    }
  }
}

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

int RobotNode::run() {
  const auto started = Clock::now();
  std::unique_lock lock(mutex_);
  for (;;) {
    cv_.wait_for(lock, std::chrono::milliseconds(50));
    if (const std::string lost = claim_lost(); !lost.empty()) throw IdInUse(lost);
    if (!roster_error_.empty()) throw std::runtime_error(roster_error_);
    if (retarget_to_) retarget_locked(lock, *retarget_to_);
    if (!target_lost_.empty()) hold_locked(target_lost_);
    refresh_status_locked();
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
                               cli::number_text(config_.start_timeout_s) +
                               " s (is twr-sim running with this robot in its roster?)");
    }
    const double silent_s = std::chrono::duration<double>(now - last_state_).count();
    if (got_state_ && config_.world_lost == NodeConfig::WorldLost::kExit &&
        silent_s > config_.silence_timeout_s) {
      throw std::runtime_error("the world went silent: no state for " +
                               cli::number_text(config_.silence_timeout_s) + " s");
    }
    if (got_state_ && config_.world_lost == NodeConfig::WorldLost::kHold && silent_s > config_.stale_after_s) {
      hold_locked("no state from the world for " + cli::number_text(std::floor(silent_s * 10.0) / 10.0) +
                  " s: holding (zero command) until a world runs");
    }
  }
}

void RobotNode::retarget_locked(std::unique_lock<std::mutex>& lock, std::uint32_t target) {
  retarget_to_.reset();
  const std::uint32_t old = config_.target.value_or(0);
  // First what the new target's states are checked and held against, then its reader.
  config_.target = target;
  target_.reset();
  target_guard_.set_topic(target);
  if (on_new_run_) on_new_run_();
  std::fprintf(stderr, "%s: target %u left the world: now tracking %u\n", config_.process_name.c_str(), old,
               target);
  lock.unlock();
  auto reader = std::make_unique<comm::Reader<twr::RobotState>>(
      participant_, comm::state_topic(target), comm::kStateProfile, comm::ReaderOptions{},
      [this](const twr::RobotState& s) { on_state(false, s); });
  lock.lock();
  std::swap(reader, target_reader_);
  lock.unlock();
  reader.reset();  // the old target's reader, outside the lock its callback takes
  lock.lock();
}

void RobotNode::hold_locked(const std::string& why) {
  if (!holding_ && hold_announced_ != why) {
    std::fprintf(stderr, "%s: %s\n", config_.process_name.c_str(), why.c_str());
    hold_announced_ = why;
  }
  holding_ = true;
  const auto now = Clock::now();
  if (now - last_hold_write_ < std::chrono::milliseconds(500)) return;
  last_hold_write_ = now;
  twr::VelocityCommand cmd;  // zero, HOLD: what a world that comes back first applies
  cmd.id(config_.id);
  cmd.seq(commands_sent_++);
  cmd.mode(twr::HOLD);
  cmd.stamp_ns(comm::monotonic_ns());
  cmd_writer_.write(cmd);
  twr::TrackerStatus& s = last_status_;
  fill_status_locked(s);
  s.health(twr::STALE_INPUT);
  s.detail(why.substr(0, 127));
  status_writer_.write(s);
  last_status_write_ = now;
}

}  // namespace twr::robot
