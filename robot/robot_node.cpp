#include "robot/robot_node.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <stdexcept>

#include "comm/clock.hpp"
#include "comm/topics.hpp"
#include "core/defaults.hpp"
#include "guard/message_check.hpp"
#include "robot/convert.hpp"

namespace twr::robot {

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

// A random non-zero claim key (0 claims nothing).
std::uint64_t draw_claim_key() {
  std::random_device rd;
  std::uint64_t key = 0;
  while (key == 0) key = (static_cast<std::uint64_t>(rd()) << 32) ^ rd();
  return key;
}

// How long the world must be silent before another participant's roster is believed: as
// long as states may stop before the robot holds for want of a world [ns].
std::int64_t takeover_ns(const protocol::LoopConfig& c) {
  return std::max<std::int64_t>(1'000'000, static_cast<std::int64_t>(c.stale_after_s * 1e9));
}

protocol::LoopConfig loop_config(const NodeConfig& c, std::uint64_t key) {
  protocol::LoopConfig l = c.loop;
  l.claim_key = key;
  return l;
}

// The mains' IDL-typed callbacks behind the loop's plain ones.
protocol::Hooks hooks(const ControlFn& control, const InputFn& on_input,
                      const NewRunFn& on_new_run) {
  protocol::Hooks h;
  h.control = [control](const protocol::State& own, const protocol::State* target,
                        const protocol::StepClock& clock) {
    const twr::RobotState o = to_idl(own);
    twr::RobotState t;
    if (target) t = to_idl(*target);
    const std::int64_t t0 = comm::monotonic_ns();
    const Decision d = control(o, target ? &t : nullptr, StepClock{clock.lockstep, clock.now_ns});
    protocol::Decision out = from_idl(d);
    out.compute_us = static_cast<double>(comm::monotonic_ns() - t0) * 1e-3;
    return out;
  };
  if (on_input) {
    h.input = [on_input](bool own, const protocol::State& s, const protocol::StepClock& received) {
      on_input(own, to_idl(s), StepClock{received.lockstep, received.now_ns});
    };
  }
  h.new_run = on_new_run;
  return h;
}

}  // namespace

RobotNode::RobotNode(const NodeConfig& config, ControlFn control, InputFn on_input,
                     NewRunFn on_new_run)
    : config_(config),
      control_(std::move(control)),
      on_input_(std::move(on_input)),
      on_new_run_(std::move(on_new_run)),
      participant_(config.loop.domain, config.loop.process_name, config.transport),
      cmd_writer_(participant_, comm::cmd_topic(config.loop.id), comm::kCmdProfile),
      status_writer_(participant_, comm::status_topic(config.loop.id), comm::kStatusProfile),
      claim_key_(draw_claim_key()),
      claim_ns_(comm::monotonic_ns()),
      pid_(static_cast<std::uint32_t>(getpid())),
      loop_(loop_config(config, claim_key_), hooks(control_, on_input_, on_new_run_), claim_ns_),
      own_guard_(config.loop.id,
                 state_limits(config.transport, INFINITY, core::kDefaultTrackWidth)),
      target_guard_(config.loop.target.value_or(0),
                    state_limits(config.transport, INFINITY, core::kDefaultTrackWidth)),
      world_source_(takeover_ns(config.loop)) {
  next_tick_ns_ = loop_.next_tick_ns(claim_ns_);
  claim_reader_ = std::make_unique<comm::Reader<twr::TrackerStatus>>(
      participant_, comm::status_topic(config.loop.id), comm::kStatusProfile, comm::ReaderOptions{},
      [this](const twr::TrackerStatus& s) { post(ClaimEvent{s}, drain_on_listener()); });
  {
    std::lock_guard lock(mutex_);
    draining_ = true;  // this thread is the drainer while it writes the first status
  }
  perform(loop_.start(comm::monotonic_ns()));  // the claim, and "waiting for the world"
  drain();
  roster_reader_ = std::make_unique<comm::Reader<twr::Roster>>(
      participant_, comm::roster_topic(), comm::kRosterProfile, comm::ReaderOptions{},
      [this](const twr::Roster& r, const comm::SampleOrigin& from) {
        post(RosterEvent{r, from.participant}, drain_on_listener());
      });
  if (config.state_batch) {
    // One reader for every state: the own and the target's entries come in one sample.
    batch_reader_ = std::make_unique<comm::Reader<twr::StateBatch>>(
        participant_, comm::state_batch_topic(), comm::kStateProfile, comm::ReaderOptions{},
        [this](const twr::StateBatch& b, const comm::SampleOrigin& from) {
          post(BatchEvent{copy_batch(b), from.participant}, drain_on_listener());
        });
  } else {
    own_reader_ = std::make_unique<comm::Reader<twr::RobotState>>(
        participant_, comm::state_topic(config.loop.id), comm::kStateProfile, comm::ReaderOptions{},
        [this](const twr::RobotState& s, const comm::SampleOrigin& from) {
          post(StateEvent{true, s, from.participant}, drain_on_listener());
        });
  }
  if (config.loop.target && !config.state_batch) {
    target_reader_ = std::make_unique<comm::Reader<twr::RobotState>>(
        participant_, comm::state_topic(*config.loop.target), comm::kStateProfile,
        comm::ReaderOptions{}, [this](const twr::RobotState& s, const comm::SampleOrigin& from) {
          post(StateEvent{false, s, from.participant}, drain_on_listener());
        });
  }
  // The node's own thread last: if creating a reader threw, no joinable thread is left
  // behind to terminate the process.
  if (config.executor == Executor::kThread) thread_ = std::thread([this] { worker_loop(); });
}

RobotNode::~RobotNode() {
  // Stop the callbacks before the state they use goes away, then the node's thread.
  batch_reader_.reset();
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

void RobotNode::post(Event e, bool here) {
  {
    std::lock_guard lock(mutex_);
    queue_.push_back(std::move(e));
    if (!here) {
      work_cv_.notify_one();
      return;
    }
    if (draining_) return;  // the thread that drains takes it next
    draining_ = true;
  }
  drain();
}

twr::StateBatch RobotNode::copy_batch(const twr::StateBatch& b) {
  twr::StateBatch out;
  {
    std::lock_guard lock(mutex_);
    if (!spare_batches_.empty()) {
      out = std::move(spare_batches_.back());
      spare_batches_.pop_back();
    }
  }
  out = b;  // into the storage of a handled batch: no allocation once it is big enough
  return out;
}

void RobotNode::drain() {
  for (;;) {
    Event e;
    {
      std::unique_lock lock(mutex_);
      if (queue_.empty()) {
        draining_ = false;
        work_cv_.notify_one();
        return;
      }
      e = std::move(queue_.front());
      queue_.pop_front();
    }
    const std::int64_t now = comm::monotonic_ns();
    const protocol::Actions actions = handle(e, now);
    {
      std::lock_guard lock(mutex_);
      next_tick_ns_ = loop_.next_tick_ns(now);
      if (auto* b = std::get_if<BatchEvent>(&e); b != nullptr && spare_batches_.size() < 4) {
        spare_batches_.push_back(std::move(b->batch));  // its entries' storage, for the next
      }
    }
    perform(actions);  // outside the lock: a status written comes back to this node's claim reader
  }
}

void RobotNode::worker_loop() {
  std::unique_lock lock(mutex_);
  for (;;) {
    work_cv_.wait(lock, [this] { return stop_ || (!queue_.empty() && !draining_); });
    if (stop_) return;
    draining_ = true;
    lock.unlock();
    drain();
    lock.lock();
  }
}

protocol::Actions RobotNode::handle(Event& e, std::int64_t now) {
  if (auto* s = std::get_if<StateEvent>(&e)) {
    // Not even checked until the world's mode is known: the lockstep world re-sends it (a
    // state the guard had remembered would come back as a repeat and never be acted on).
    if (!loop_.accepts_states()) return {};
    guard::StateGuard& guard = s->own ? own_guard_ : target_guard_;
    switch (judge_source(s->participant, s->state.seq(), guard, now)) {
      case protocol::WorldSource::Verdict::kUnknown:
        return {};  // no roster yet: no world to believe
      case protocol::WorldSource::Verdict::kForeign:
        return loop_.on_dropped(now);
      default:
        break;
    }
    if (guard.check(s->state, now).kind == guard::Verdict::kDrop) return loop_.on_dropped(now);
    return loop_.on_state(s->own, from_idl(s->state), now);
  }
  if (auto* b = std::get_if<BatchEvent>(&e)) return handle_batch(*b, now);
  if (auto* r = std::get_if<RosterEvent>(&e)) return handle_roster(*r, now);
  if (auto* c = std::get_if<ClaimEvent>(&e)) {
    const twr::TrackerStatus& st = c->status;
    if (st.claim_key() == claim_key_) return {};  // this node's own status
    return loop_.on_claim(
        protocol::ClaimIn{st.claim_key(), st.claim_settled(), process_text(st.pid())}, now);
  }
  if (std::holds_alternative<TickEvent>(e)) {
    // The world went silent and another participant's roster was kept: a restarted world.
    if (world_source_.tick(now) && kept_roster_) {
      const twr::Roster r = std::move(*kept_roster_);
      kept_roster_.reset();
      return apply_roster(r, now);
    }
    return loop_.tick(now);
  }
  if (auto* stop = std::get_if<StopEvent>(&e)) return loop_.on_stop(stop->signal, now);
  return loop_.on_resume(now);
}

protocol::Actions RobotNode::apply_roster(const twr::Roster& roster, std::int64_t now) {
  // The world's wheel limits bound the states it sends; a new run starts at seq 0.
  const guard::StateLimits limits =
      state_limits(config_.transport, roster.max_wheel_speed(), roster.track_width());
  own_guard_.set_limits(limits);
  target_guard_.set_limits(limits);
  if (roster.epoch() != roster_epoch_) {
    roster_epoch_ = roster.epoch();
    own_guard_.reset();
    target_guard_.reset();
  }
  return loop_.on_roster(from_idl(roster), now);
}

void RobotNode::perform(const protocol::Actions& a) {
  for (protocol::Command c : a.commands) {
    // Stamped just before its first write (the send time); a re-send of it is the same sample.
    if (!last_stamp_ || last_stamp_->first != c.seq)
      last_stamp_.emplace(c.seq, comm::monotonic_ns());
    c.stamp_ns = last_stamp_->second;
    cmd_writer_.write(to_idl(c));
  }
  if (a.status) write_status(*a.status);
  for (const std::string& note : a.notes)
    std::fprintf(stderr, "%s: %s\n", config_.loop.process_name.c_str(), note.c_str());
  if (a.retarget) {
    // What the new target's states are checked against now; its reader is made by run().
    target_guard_.set_topic(*a.retarget);
  }
  if (a.retarget || a.exit) {
    {
      std::lock_guard lock(mutex_);
      if (a.retarget) retarget_to_ = a.retarget;
      if (a.exit) exit_ = a.exit;
    }
    cv_.notify_all();
  }
}

void RobotNode::retarget(std::uint32_t target) {
  config_.loop.target = target;
  if (config_.state_batch) return;  // the new target's entry is in the same batch
  auto reader = std::make_unique<comm::Reader<twr::RobotState>>(
      participant_, comm::state_topic(target), comm::kStateProfile, comm::ReaderOptions{},
      [this](const twr::RobotState& s, const comm::SampleOrigin& from) {
        post(StateEvent{false, s, from.participant}, drain_on_listener());
      });
  {
    std::lock_guard lock(mutex_);
    std::swap(reader, target_reader_);
  }
  reader.reset();  // the old target's reader, outside the lock its callback takes
}

// The participants this robot's participant discovered, for its error messages: a robot
// that never hears the world says whether it saw the world's participant at all.
std::string RobotNode::discovered() const {
  std::string names;
  std::size_t n = 0;
  for (const comm::PeerInfo& p : participant_.peers()) {
    names += (n++ ? ", " : ": ") + p.name;
  }
  return " [" + std::to_string(n) + " participant(s) discovered" + names + "]";
}

int RobotNode::run(const Signals& signals) {
  unsigned resumes_seen = signals.resumes ? signals.resumes() : 0;
  for (;;) {
    std::optional<std::uint32_t> retarget_to;
    std::optional<protocol::Exit> exit;
    {
      std::unique_lock lock(mutex_);
      const std::chrono::steady_clock::time_point wake{std::chrono::nanoseconds(next_tick_ns_)};
      cv_.wait_until(
          lock, std::min(wake, std::chrono::steady_clock::now() + std::chrono::milliseconds(50)),
          [this] { return exit_ || retarget_to_; });
      std::swap(retarget_to, retarget_to_);
      exit = exit_;
    }
    if (retarget_to) retarget(*retarget_to);
    if (exit) {
      switch (exit->kind) {
        case protocol::Exit::Kind::kIdInUse:
          throw IdInUse(exit->why);
        case protocol::Exit::Kind::kError:
          throw std::runtime_error(exit->why + discovered());
        case protocol::Exit::Kind::kEnd:
          break;
      }
      if (exit->code == 0 || exit->code == 2) {
        status_writer_.wait_for_acknowledgments(std::chrono::milliseconds(500));
      }
      return exit->code;
    }
    if (const int sig = signals.stop ? signals.stop() : 0; sig != 0) {
      post(StopEvent{sig}, drain_on_listener());
    } else if (const unsigned n = signals.resumes ? signals.resumes() : 0; n != resumes_seen) {
      resumes_seen = n;
      post(ResumeEvent{}, drain_on_listener());
    }
    post(TickEvent{}, drain_on_listener());
  }
}

}  // namespace twr::robot
