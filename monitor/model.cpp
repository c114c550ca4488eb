#include "monitor/model.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>

#include "guard/message_check.hpp"
#include "guard/sample_guard.hpp"

namespace twr::monitor {
namespace {

constexpr std::size_t kTrail = 80;     // points of 0.1 s
constexpr std::size_t kHistory = 200;  // points of 0.1 s
constexpr std::size_t kAlerts = 100;

bool finite_state(const twr::RobotState& s) {
  return std::isfinite(s.x()) && std::isfinite(s.y()) && std::isfinite(s.psi()) &&
         std::isfinite(s.u()) && std::isfinite(s.r()) && std::isfinite(s.sim_time());
}

std::int64_t comm_now() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec * 1'000'000'000LL + ts.tv_nsec;
}

template <typename T>
void push_bounded(std::deque<T>& q, T v, std::size_t n) {
  q.push_back(v);
  while (q.size() > n) q.pop_front();
}

}  // namespace

LatencySummary LatencySummary::of(const core::LatencyHistogram& h) {
  return {h.count(),         h.percentile(0.5), h.percentile(0.9), h.percentile(0.99),
          h.percentile(0.999), h.max(),         h.mean(),          h.stddev()};
}

const char* health_name(Health h) {
  switch (h) {
    case Health::kOk: return "OK";
    case Health::kStale: return "STALE";
    case Health::kLost: return "LOST";
    case Health::kStopped: return "STOPPED";
    case Health::kWaiting: return "WAITING";
  }
  return "?";
}

// Unsized here, so that a list of another length than the header's (one per reason) fails to
// compile.
const char* const kDropKeys[] = {"non_finite",   "out_of_limits", "wrong_id",
                                 "seq_repeated", "seq_backwards", "future_stamp",
                                 "foreign_writer"};
static_assert(std::size(kDropKeys) == guard::kReasons);

Model::Model(Thresholds thresholds) : th_(thresholds) {}

RobotView* Model::find(std::uint32_t id) {
  const auto it = robots_.find(id);
  return it == robots_.end() ? nullptr : &it->second;
}

void Model::alert(std::int64_t now_ns, std::string text) {
  alerts_.push_back({now_ns, std::move(text)});
  while (alerts_.size() > kAlerts) alerts_.pop_front();
}

void Model::on_roster(const twr::Roster& roster) {
  std::lock_guard lock(mutex_);
  if (const std::string fault = guard::roster_fault(roster); !fault.empty()) {
    ++bad_rosters_;  // dropped: nothing acts on it
    alert(comm_now(), "roster dropped: " + fault);
    return;
  }
  const bool changed = !roster_ || roster_->epoch() != roster.epoch() ||
                       roster_->robots().size() != roster.robots().size();
  const bool new_run = roster_ && roster_->epoch() != roster.epoch();
  const int old_state = new_run ? -1 : (roster_ ? static_cast<int>(roster_->state()) : -1);
  if (new_run) {  // a new world on this domain: its steps start from 0 again
    robots_.clear();
    hist_.clear();
    close_pairs_.clear();
    world_.reset();
  }
  roster_ = roster;
  order_.clear();
  // Followed (a view, readers): this roster's ids, up to kMaxRobots; Link::sync reclaims
  // the readers of ids no roster names any more.
  named_.clear();
  for (const twr::RosterEntry& e : roster.robots()) {
    if (named_.size() >= kMaxRobots && !named_.count(e.id())) continue;
    RobotView& v = robots_[e.id()];
    v.id = e.id();
    v.leader = e.role() == twr::LEADER;
    v.target = e.target();
    order_.push_back(e.id());
    named_.insert(e.id());
  }
  const std::int64_t now = comm_now();
  if (changed) alert(now, "roster: " + std::to_string(order_.size()) + " robots");
  if (static_cast<int>(roster.state()) != old_state) {
    if (roster.state() == twr::RUN_FINISHED) alert(now, "run finished: " + roster.detail().to_string());
    if (roster.state() == twr::RUN_ABORTED) alert(now, "run ABORTED: " + roster.detail().to_string());
  }
}

void Model::on_state(const twr::RobotState& s, std::int64_t recv_ns) {
  std::lock_guard lock(mutex_);
  RobotView* v = find(s.id());
  if (v == nullptr) return;  // not (yet) in the roster
  if (!finite_state(s)) {
    ++v->bad_samples;
    alert(recv_ns, "robot " + std::to_string(s.id()) + ": bad state sample dropped");
    return;
  }
  if (v->state && s.seq() <= v->state->seq()) return;  // a re-send or out of order
  if (v->state_recv_ns != 0) {
    const double dt_us = static_cast<double>(recv_ns - v->state_recv_ns) * 1e-3;
    hist_[s.id()].interarrival.add(dt_us);
    // Average the period, not its inverse: bursts (dt ~ 0) would dominate a mean of 1/dt.
    v->mean_period_us = v->mean_period_us == 0.0 ? dt_us : 0.95 * v->mean_period_us + 0.05 * dt_us;
    v->state_rate_hz = v->mean_period_us > 0.0 ? 1e6 / v->mean_period_us : 0.0;
  }
  hist_[s.id()].state_hop.add(static_cast<double>(recv_ns - s.stamp_ns()) * 1e-3);
  const bool new_tick = !v->state || std::floor(s.sim_time() * 10.0) != std::floor(v->state->sim_time() * 10.0);
  v->state = s;
  v->state_recv_ns = recv_ns;
  ++v->states;
  if (new_tick) push_bounded(v->trail, TrailPoint{s.x(), s.y()}, kTrail);
  // Gap to the target and proximity alerts.
  if (v->target >= 0) {
    if (RobotView* t = find(static_cast<std::uint32_t>(v->target)); t && t->state) {
      v->gap_m = std::hypot(t->state->x() - s.x(), t->state->y() - s.y());
    }
  }
  for (auto& [id, other] : robots_) {
    if (id == s.id() || !other.state) continue;
    const double d = std::hypot(other.state->x() - s.x(), other.state->y() - s.y());
    const std::uint32_t me = s.id();
    const std::pair<std::uint32_t, std::uint32_t> key{std::min(id, me), std::max(id, me)};
    bool& close = close_pairs_[key];
    if (d < th_.close_m && !close) {
      char buf[96];
      std::snprintf(buf, sizeof buf, "robots %u and %u closer than %.2f m (%.3f m)", key.first,
                    key.second, th_.close_m, d);
      alert(recv_ns, buf);
    }
    close = d < th_.close_m;
  }
}

void Model::on_command(const twr::VelocityCommand& c, std::int64_t recv_ns) {
  std::lock_guard lock(mutex_);
  RobotView* v = find(c.id());
  if (v == nullptr) return;
  if (v->cmd && c.seq() <= v->cmd->seq() && c.state_seq() <= v->cmd->state_seq()) return;
  hist_[c.id()].cmd_hop.add(static_cast<double>(recv_ns - c.stamp_ns()) * 1e-3);
  hist_[c.id()].loop.add(static_cast<double>(recv_ns - c.state_stamp_ns()) * 1e-3);
  v->cmd = c;
  v->cmd_recv_ns = recv_ns;
  ++v->commands;
  if (c.has_error()) {
    const double e = std::hypot(c.x_e(), c.y_e());
    v->max_error_m = std::max(v->max_error_m, e);
    const auto tick = v->state ? static_cast<std::int64_t>(std::floor(v->state->sim_time() * 10.0)) : -1;
    if (tick != v->error_tick) {
      push_bounded(v->error_history, e, kHistory);
      v->error_tick = tick;
    }
  }
}

void Model::on_status(std::uint32_t topic_id, const twr::TrackerStatus& s) {
  std::lock_guard lock(mutex_);
  RobotView* v = find(topic_id);
  if (v == nullptr) return;
  if (s.id() != topic_id) {
    ++v->bad_samples;
    alert(comm_now(), "robot " + std::to_string(topic_id) + ": status sample dropped (it claims id " +
                          std::to_string(s.id()) + ")");
    return;
  }
  const std::uint64_t before = v->status ? v->status->state_drops().total() : 0;
  if (s.state_drops().total() > before) {
    alert(comm_now(), "robot " + std::to_string(s.id()) + ": " +
                          std::to_string(s.state_drops().total()) + " state samples dropped (" +
                          s.state_drops().last_detail().to_string() + ")");
  }
  if (s.safety_bound() && !(v->status && v->status->safety_bound())) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "robot %u: safety filter caps its speed (gap %.2f m)", s.id(), s.gap());
    alert(comm_now(), buf);
  }
  v->status = s;
}

void Model::on_dropped(std::uint32_t topic_id, const char* kind, twr::DropReason reason,
                       std::int64_t recv_ns) {
  std::lock_guard lock(mutex_);
  RobotView* v = find(topic_id);
  if (v == nullptr) return;
  ++v->bad_samples;
  alert(recv_ns, "robot " + std::to_string(topic_id) + ": " + kind + " sample dropped (" +
                     guard::reason_name(reason) + ")");
}

void Model::on_world(const twr::WorldStatus& w) {
  std::lock_guard lock(mutex_);
  const std::uint64_t before = world_ ? world_->cmd_drops().total() : 0;
  if (w.cmd_drops().total() > before) {
    alert(comm_now(), "world: " + std::to_string(w.cmd_drops().total()) + " commands dropped (" +
                          w.cmd_drops().last_detail().to_string() + ")");
  }
  world_ = w;
  for (const twr::RobotLink& l : w.robots()) {
    RobotView* v = find(l.id());
    if (v == nullptr) continue;
    // Another writer on a robot's commands: said once each time the count rises above 1.
    if (l.cmd_writers() > 1 && l.cmd_writers() > (v->link ? v->link->cmd_writers() : 1u)) {
      alert(comm_now(), "robot " + std::to_string(l.id()) + ": " + std::to_string(l.cmd_writers()) +
                            " writers on twr/" + std::to_string(l.id()) +
                            "/cmd (something besides the robot writes its commands)");
    }
    v->link = l;
  }
}

void Model::tick(std::int64_t now_ns) {
  std::lock_guard lock(mutex_);
  const double period_s = roster_ && roster_->dt() > 0.0 ? roster_->dt() : 0.01;
  const bool ended = roster_ && (roster_->state() == twr::RUN_FINISHED ||
                                 roster_->state() == twr::RUN_ABORTED);
  for (std::uint32_t id : order_) {
    RobotView& v = robots_[id];
    Health h = Health::kWaiting;
    if (ended) {
      h = Health::kStopped;
    } else if (v.state) {
      const double age = static_cast<double>(now_ns - v.state_recv_ns) * 1e-9;
      const double cmd_age = v.cmd ? static_cast<double>(now_ns - v.cmd_recv_ns) * 1e-9 : 1e9;
      const bool braking = v.link && v.link->braking();
      // Lockstep worlds wait as long as a robot needs: no wall-clock staleness there.
      const bool lockstep = roster_ && roster_->lockstep();
      if (!lockstep && age > th_.lost_s) {
        h = Health::kLost;
      } else if (braking) {
        h = Health::kStopped;
      } else if (!lockstep && (age > th_.stale_periods * std::max(period_s, 0.005) ||
                               cmd_age > th_.cmd_stale_s)) {
        h = Health::kStale;
      } else {
        h = Health::kOk;
      }
    }
    if (h != v.health && (h == Health::kStale || h == Health::kLost)) {
      ++v.stale_events;
      alert(now_ns, "robot " + std::to_string(id) + ": " + health_name(h) +
                        (h == Health::kLost ? " (no state)" : " (data stale, deadline missed)"));
    }
    v.health = h;
  }
}

Snapshot Model::snapshot(std::int64_t now_ns) const {
  std::lock_guard lock(mutex_);
  Snapshot s;
  s.now_ns = now_ns;
  s.roster = roster_;
  s.world = world_;
  s.bad_rosters = bad_rosters_;
  for (std::uint32_t id : order_) {
    RobotView v = robots_.at(id);
    if (const auto it = hist_.find(id); it != hist_.end()) {
      v.state_hop = LatencySummary::of(it->second.state_hop);
      v.cmd_hop = LatencySummary::of(it->second.cmd_hop);
      v.loop = LatencySummary::of(it->second.loop);
      v.interarrival = LatencySummary::of(it->second.interarrival);
    }
    if (const auto t = robots_.find(static_cast<std::uint32_t>(v.target));
        v.status && !v.leader && t != robots_.end() && !t->second.leader && t->second.status &&
        t->second.status->spacing_l2() > 0.0) {
      v.string_ratio = v.status->spacing_l2() / t->second.status->spacing_l2();
    }
    s.robots.push_back(std::move(v));
  }
  s.alerts.assign(alerts_.begin(), alerts_.end());
  return s;
}

std::vector<std::uint32_t> Model::roster_ids() const {
  std::vector<std::uint32_t> out;
  roster_ids(out);
  return out;
}

void Model::roster_ids(std::vector<std::uint32_t>& out) const {
  std::lock_guard lock(mutex_);
  out.assign(order_.begin(), order_.end());
}

std::size_t Model::followed() const {
  std::lock_guard lock(mutex_);
  return named_.size();
}

int Model::run_state() const {
  std::lock_guard lock(mutex_);
  return roster_ ? static_cast<int>(roster_->state()) : -1;
}

}  // namespace twr::monitor
