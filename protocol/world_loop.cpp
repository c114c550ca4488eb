#include "protocol/world_loop.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace twr::protocol {
namespace {

std::string seconds_text(std::int64_t ns) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", static_cast<double>(ns) * 1e-9);
  return buf;
}

void require(bool ok, const char* field, const std::string& value) {
  if (!ok)
    throw std::invalid_argument(std::string("WorldLoopConfig.") + field + ": bad value " + value);
}

}  // namespace

core::Velocity commanded_velocity(const Command& c) {
  if (c.mode != Mode::kTrack) return {};  // HOLD and BRAKE mean zero
  return {c.u, c.r};
}

void WorldLoopConfig::validate() const {
  require(robots >= 1, "robots", std::to_string(robots));
  require(labels.empty() || labels.size() == robots, "labels",
          std::to_string(labels.size()) + " for " + std::to_string(robots) + " robots");
  require(dt > 0.0 && std::isfinite(dt), "dt", std::to_string(dt));
  require(resend_ns > 0, "resend_ns", std::to_string(resend_ns));
  require(silence_ns > 0, "silence_ns", std::to_string(silence_ns));
  require(cmd_timeout_ns > 0, "cmd_timeout_ns", std::to_string(cmd_timeout_ns));
  require(remove_after_ns >= 0, "remove_after_ns", std::to_string(remove_after_ns));
  require(writer_window_ns > 0, "writer_window_ns", std::to_string(writer_window_ns));
  require(takeover_ns > 0, "takeover_ns", std::to_string(takeover_ns));
}

WorldLoop::WorldLoop(WorldLoopConfig config) : c_(std::move(config)) {
  c_.validate();
  if (c_.labels.empty()) {
    for (std::size_t i = 0; i < c_.robots; ++i)
      c_.labels.push_back("robot index " + std::to_string(i));
  }
  period_ns_ = static_cast<std::int64_t>(std::llround(c_.dt * 1e9));
  writers_.resize(c_.robots);
  reported_writers_.assign(c_.robots, 1);
  kept_.resize(c_.robots);
  primary_.resize(c_.robots);
  heard_ns_.assign(c_.robots, 0);
  plan_.resize(c_.robots);
  view_.resize(c_.robots);
  for (auto& w : writers_) w.reserve(kMaxWriters);
  out_.reserve(8 + 3 * c_.robots);
}

Action& WorldLoop::emit(Action::Kind kind, std::size_t robot) {
  Action& a = out_.emplace_back();
  a.kind = kind;
  a.k = k_;
  a.robot = robot;
  return a;
}

std::int64_t WorldLoop::next_deadline() const noexcept {
  return t0_ + static_cast<std::int64_t>(k_ + 1) * period_ns_;
}

std::uint64_t WorldLoop::late_steps() const noexcept {
  std::uint64_t n = 0;
  for (const RobotView& v : view_) n += v.late_steps;
  return n;
}

std::uint64_t WorldLoop::drops() const noexcept {
  std::uint64_t n = 0;
  for (const RobotView& v : view_) n += v.drops_seq + v.drops_unpublished;
  return n;
}

const std::vector<Action>& WorldLoop::start(std::int64_t now) {
  out_.clear();
  if (started_) return out_;
  started_ = true;
  t0_ = last_send_ns_ = step_start_ns_ = now;
  std::fill(heard_ns_.begin(), heard_ns_.end(), now);
  emit(Action::kPublishStates);
  return out_;
}

const std::vector<Action>& WorldLoop::stop(std::int64_t /*now*/) {
  out_.clear();
  if (!ended_) end(EndCode::kStopped, "stopped");
  return out_;
}

void WorldLoop::end(EndCode code, std::string why) {
  ended_ = true;
  Action& a = emit(Action::kEnd);
  a.code = code;
  a.why = std::move(why);
}

// The per-writer seq rule. A writer's counter is its own: nothing another writer sends
// moves it, and a new writer (a restarted robot) starts its own.
Verdict WorldLoop::accept_seq(const Command& c) {
  std::vector<WriterEntry>& ws = writers_[c.robot];
  auto it =
      std::find_if(ws.begin(), ws.end(), [&](const WriterEntry& w) { return w.key == c.writer; });
  if (it == ws.end()) {
    if (ws.size() == kMaxWriters) {
      // Bounded: the least recently heard writer goes, never the robot's own (the one last
      // used), so that newcomers cannot push it out and take over while it lives.
      const std::optional<std::uint64_t>& primary = primary_[c.robot];
      auto victim = ws.end();
      for (auto w = ws.begin(); w != ws.end(); ++w) {
        if (primary && w->key == *primary) continue;
        if (victim == ws.end() || w->heard_ns < victim->heard_ns) victim = w;
      }
      ws.erase(victim);
    }
    ws.push_back({c.writer, c.seq, c.received_ns});
    return Verdict::kAnswer;
  }
  if (c.seq < it->last_seq) {
    ++view_[c.robot].drops_seq;
    drop_ = Drop::kSeqBackwards;
    return Verdict::kDropped;
  }
  // An equal seq is a repeat (the same answer again): it goes on to the step rules, which
  // ignore a duplicate answer; another writer's repeat may take over a silent robot.
  it->heard_ns = c.received_ns;
  it->last_seq = c.seq;
  return Verdict::kAnswer;
}

void WorldLoop::count_writers(std::size_t i, std::int64_t now) {
  std::size_t n = 0;
  for (const WriterEntry& w : writers_[i]) n += now - w.heard_ns <= c_.writer_window_ns;
  view_[i].writers = n;
  if (n > 1 && n != reported_writers_[i]) {
    emit(Action::kWriters, i).count = n;
  }
  reported_writers_[i] = n;
}

const std::vector<Action>& WorldLoop::on_command(const Command& c) {
  out_.clear();
  verdict_ = Verdict::kIgnored;
  drop_ = Drop::kNone;
  if (!started_ || ended_) return out_;
  if (c.robot >= c_.robots) {
    verdict_ = Verdict::kDropped;
    return out_;
  }
  verdict_ = accept_seq(c);
  count_writers(c.robot, c.received_ns);
  if (verdict_ == Verdict::kDropped) return out_;
  if (c.state_seq > k_) {  // answers a state this world has not published: no answer
    ++view_[c.robot].drops_unpublished;
    drop_ = Drop::kUnpublished;
    verdict_ = Verdict::kDropped;
    return out_;
  }
  if (other_writer_while_robot_lives(c)) return out_;
  heard_ns_[c.robot] = c.received_ns;
  if (c_.lockstep) {
    lockstep_answer(c);
  } else {
    realtime_offer(c);
  }
  if (verdict_ == Verdict::kAnswer || verdict_ == Verdict::kKept) primary_[c.robot] = c.writer;
  return out_;
}

// A writer that is not the robot's, while the robot's writer lives: not used; at or
// below the robot writer's seq it is dropped as the per-robot seq rule would.
bool WorldLoop::other_writer_while_robot_lives(const Command& c) {
  const std::optional<std::uint64_t>& primary = primary_[c.robot];
  if (!primary || *primary == c.writer) return false;
  const std::vector<WriterEntry>& ws = writers_[c.robot];
  const auto it =
      std::find_if(ws.begin(), ws.end(), [&](const WriterEntry& w) { return w.key == *primary; });
  if (it == ws.end() || c.received_ns - it->heard_ns > c_.takeover_ns)
    return false;  // silent: take over
  verdict_ = Verdict::kIgnored;
  if (c.seq <= it->last_seq) {
    ++view_[c.robot].drops_seq;
    drop_ = c.seq == it->last_seq ? Drop::kSeqRepeated : Drop::kSeqBackwards;
    verdict_ = Verdict::kDropped;
  }
  return true;
}

void WorldLoop::lockstep_answer(const Command& c) {
  // The first answer per robot to step k; a HOLD (state_seq 0) answers the current step.
  if (kept_[c.robot] || (c.mode != Mode::kHold && c.state_seq != k_)) {
    verdict_ = Verdict::kIgnored;  // duplicate or stale
    return;
  }
  kept_[c.robot] = c;
  verdict_ = Verdict::kAnswer;
  if (++answered_ == c_.robots) advance(c.received_ns);
}

void WorldLoop::realtime_offer(const Command& c) {
  std::optional<Command>& kept = kept_[c.robot];
  // The newest answer by state_seq; a HOLD (state_seq 0) is the robot's newest word.
  if (c.mode != Mode::kHold && kept && c.state_seq < kept->state_seq) {
    verdict_ = Verdict::kIgnored;  // stale
    return;
  }
  const bool first = c.mode != Mode::kHold && (!kept || kept->state_seq != c.state_seq);
  kept = c;
  view_[c.robot].received_ns = c.received_ns;
  verdict_ = first ? Verdict::kAnswer : Verdict::kKept;
}

void WorldLoop::status_if_due() {
  const double t = static_cast<double>(k_) * c_.dt;
  const auto tick = static_cast<std::int64_t>(std::floor(t * core::kStatusRateHz + 1e-9));
  if (tick != status_tick_) {
    status_tick_ = tick;
    emit(Action::kPublishStatus);
  }
}

void WorldLoop::advance(std::int64_t now) {
  if (c_.lockstep) {
    for (std::size_t i = 0; i < c_.robots; ++i) {
      const Command& cmd = *kept_[i];
      plan_[i] = {commanded_velocity(cmd), cmd.error, cmd.state_seq, false, false};
      view_[i].answered = cmd.state_seq;
      view_[i].received_ns = cmd.received_ns;
      kept_[i].reset();
    }
    answered_ = 0;
  }
  emit(Action::kRecord);
  if (c_.steps != 0 && k_ == c_.steps) {
    end(EndCode::kFinished, "finished");
    return;
  }
  emit(Action::kStep);
  ++k_;
  emit(Action::kPublishStates);
  last_send_ns_ = step_start_ns_ = now;
  status_if_due();
}

const std::vector<Action>& WorldLoop::tick(std::int64_t now) {
  out_.clear();
  if (!started_ || ended_) return out_;
  if (c_.lockstep) {
    for (std::size_t i = 0; i < c_.robots; ++i) {
      if (!kept_[i] && now - std::max(heard_ns_[i], step_start_ns_) > c_.silence_ns) {
        end(EndCode::kAborted, c_.labels[i] + " answered no state for " +
                                   seconds_text(c_.silence_ns) + " s (step " + std::to_string(k_) +
                                   ")");
        return out_;
      }
    }
    if (now - last_send_ns_ >= c_.resend_ns) {  // best-effort may have lost state k somewhere
      emit(Action::kResend);
      ++resends_;
      last_send_ns_ = now;
    }
    return out_;
  }
  const std::int64_t due = next_deadline();
  if (now < due) return out_;
  if (now - due > period_ns_) ++overruns_;  // woke more than a period after the deadline
  max_lateness_ns_ = std::max(max_lateness_ns_, now - due);
  for (std::size_t i = 0; i < c_.robots; ++i) {
    RobotView& v = view_[i];
    const std::optional<Command>& cmd = kept_[i];
    PlanEntry& p = plan_[i];
    // Late: the answer to state k was not in when step k + 1 was due (not: when this
    // tick came, which may be later).
    p.late = !cmd || cmd->state_seq != k_ || cmd->received_ns > due;
    p.braking = !cmd || now - cmd->received_ns > c_.cmd_timeout_ns;
    if (!v.removed && c_.remove_after_ns > 0 && cmd &&
        now - cmd->received_ns > c_.remove_after_ns) {
      v.removed = true;
      emit(Action::kRemove, i);
      emit(Action::kPublishRoster, i);
    }
    if (p.braking && !v.braking && cmd) emit(Action::kBrake, i);
    v.braking = p.braking;
    p.answered = cmd ? std::optional(cmd->state_seq) : std::nullopt;
    v.answered = p.answered;
    if (p.braking) {
      p.velocity = {};  // brake at the wheels' acceleration limit
      p.error.reset();
    } else {
      p.velocity = commanded_velocity(*cmd);
      p.error = cmd->error;
    }
    if (v.removed) continue;
    if (p.late) ++v.late_steps;
    if (p.braking) ++braking_steps_;
  }
  advance(now);
  return out_;
}

int batch_readers_missing(int matched, std::size_t robots, int monitors) {
  const long want = static_cast<long>(robots) + std::max(monitors, 0);
  return static_cast<int>(std::max(0L, want - matched));
}

bool robot_matched(const std::vector<ParticipantKey>& cmd_writers,
                   const std::vector<ParticipantKey>& own_state_readers,
                   const std::vector<ParticipantKey>* target_state_readers) {
  const auto has = [](const std::vector<ParticipantKey>& set, const ParticipantKey& p) {
    return std::find(set.begin(), set.end(), p) != set.end();
  };
  for (const ParticipantKey& p : cmd_writers) {
    if (has(own_state_readers, p) &&
        (target_state_readers == nullptr || has(*target_state_readers, p))) {
      return true;
    }
  }
  return false;
}

}  // namespace twr::protocol
