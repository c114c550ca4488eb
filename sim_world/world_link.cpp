#include "sim_world/world_link.hpp"

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "cli/text.hpp"
#include "comm/clock.hpp"
#include "comm/topics.hpp"
#include "protocol/world_loop.hpp"

namespace twr::sim {

WorldLink::WorldLink(const LiveConfig& c, bool lockstep, CommandSink sink)
    : config_(c),
      lockstep_(lockstep),
      noise_(c.seed),
      epoch_(static_cast<std::uint64_t>(comm::monotonic_ns())),
      participant_(c.domain, "twr-sim", c.transport),
      roster_(participant_, comm::roster_topic(), comm::kRosterProfile),
      status_(participant_, comm::world_status_topic(), comm::kStatusProfile) {
  std::map<int, std::size_t> index;
  for (std::size_t i = 0; i < c.robots.size(); ++i) index[c.robots[i].id] = i;
  // Readers expected on each state topic: the robot itself, every follower of it, and
  // the monitors the run was told to wait for.
  state_readers_.assign(c.robots.size(), 1 + c.monitors);
  for (const ScenarioRobot& r : c.robots) {
    if (r.target < 0) continue;
    const auto it = index.find(r.target);
    if (it == index.end()) {
      throw std::invalid_argument("robot " + std::to_string(r.id) + " tracks unknown robot " +
                                  std::to_string(r.target));
    }
    ++state_readers_[it->second];
  }
  if (!c.record_path.empty()) {
    record_.reset(std::fopen(c.record_path.c_str(), "w"));
    if (!record_) throw std::runtime_error("--record: cannot open '" + c.record_path + "'");
    std::fprintf(record_.get(), "%s\n", lockstep ? kCsvHeader : kRealtimeCsvHeader);
    flush_record(-1.0);
  }
  if (c.state_batch) batch_.emplace(participant_, comm::state_batch_topic(), comm::kStateProfile);
  states_.reserve(c.robots.size());
  last_states_.resize(c.robots.size());
  removed_.assign(c.robots.size(), 0);
  commands_.reserve(c.robots.size());
  guard::CommandLimits limits;
  // CLOCK_MONOTONIC stamps compare only between processes of one host.
  limits.check_stamps = c.transport.kind != comm::TransportKind::kUdpInterface;
  for (const ScenarioRobot& r : c.robots)
    guards_.emplace_back(static_cast<std::uint32_t>(r.id), limits);
  for (std::size_t i = 0; i < c.robots.size(); ++i) {
    const auto id = static_cast<std::uint32_t>(c.robots[i].id);
    // With the batch, the per-robot topics stay for tools (written while read).
    states_.emplace_back(participant_, comm::state_topic(id), comm::kStateProfile);
    commands_.emplace_back(participant_, comm::cmd_topic(id), comm::kCmdProfile,
                           comm::ReaderOptions{},
                           [this, sink, i](const twr::VelocityCommand& cmd, const comm::SampleOrigin& from) {
                             const std::int64_t now = comm::monotonic_ns();
                             {
                               std::lock_guard lock(guards_mutex_);
                               if (guards_[i].check_fields(cmd, now).kind == guard::Verdict::kDrop) {
                                 last_dropped_ = i;
                                 return;
                               }
                             }
                             sink(i, cmd, from.writer, now);
                           });
  }
}

WorldLink::~WorldLink() { commands_.clear(); }

std::string WorldLink::robot_label(std::size_t i) const {
  const ScenarioRobot& r = config_.robots[i];
  return r.target < 0 ? "robot " + std::to_string(r.id) + " (leader)"
                      : "robot " + std::to_string(r.id) + " (follower of " +
                            std::to_string(r.target) + ")";
}

void WorldLink::publish_roster(twr::RunState state, const std::string& detail) {
  twr::Roster roster;
  for (std::size_t i = 0; i < config_.robots.size(); ++i) {
    const ScenarioRobot& r = config_.robots[i];
    if (removed_[i]) continue;
    twr::RosterEntry e;
    e.id(static_cast<std::uint32_t>(r.id));
    e.role(r.target < 0 ? twr::LEADER : twr::FOLLOWER);
    e.target(r.target);
    roster.robots().push_back(e);
  }
  roster.dt(config_.dt);
  roster.lockstep(lockstep_);
  roster.epoch(epoch_);
  roster.state(state);
  roster.final_seq(config_.steps);
  roster.detail(detail.substr(0, 128));
  roster.max_wheel_speed(config_.limits.max_wheel_speed);
  roster.track_width(config_.limits.track_width);
  roster_.write(roster);
}

bool WorldLink::wait_for_discovery() {
  using Clock = std::chrono::steady_clock;
  const auto started = Clock::now();
  const auto deadline = started + std::chrono::duration<double>(config_.start_timeout_s);
  std::map<int, std::size_t> index;
  for (std::size_t i = 0; i < size(); ++i) index[config_.robots[i].id] = i;
  for (;;) {
    std::ostringstream missing;
    std::vector<std::vector<std::string>> readers(size());
    for (std::size_t i = 0; i < size(); ++i)
      readers[i] = batch_ ? batch_->matched_participants() : states_[i].matched_participants();
    const auto state_topic = [this](std::size_t i) {
      return batch_ ? batch_->topic() : states_[i].topic();
    };
    for (std::size_t i = 0; i < size(); ++i) {
      const ScenarioRobot& r = config_.robots[i];
      const std::size_t target = r.target < 0 ? i : index.at(r.target);
      const auto writers = commands_[i].matched_participants();
      if (writers.empty()) {
        missing << "\n  " << robot_label(i) << ": no writer on " << commands_[i].topic();
      } else if (!protocol::robot_matched(writers, readers[i], r.target < 0 ? nullptr : &readers[target])) {
        missing << "\n  " << robot_label(i) << ": no participant both writes "
                << commands_[i].topic() << " and reads " << state_topic(i)
                << (r.target < 0 || batch_ ? std::string() : " and " + state_topic(target));
      }
      if (!batch_ && states_[i].matched() < state_readers_[i]) {
        missing << "\n  " << robot_label(i) << ": " << states_[i].matched() << " of "
                << state_readers_[i] << " readers on " << states_[i].topic();
      }
    }
    // The batch topic: every robot and every monitor reads it.
    if (batch_ &&
        protocol::batch_readers_missing(batch_->matched(), size(), config_.monitors) > 0) {
      missing << "\n  " << batch_->matched() << " of " << size() + config_.monitors
              << " readers (1 per robot + " << config_.monitors << " monitor(s)) on "
              << batch_->topic();
    }
    if (missing.str().empty()) {
      const double took = std::chrono::duration<double>(Clock::now() - started).count();
      std::fprintf(stderr, "twr-sim: every endpoint matched after %.3f s\n", took);
      return true;
    }
    if (stop_requested()) return false;
    if (Clock::now() > deadline) {
      throw std::runtime_error("discovery incomplete after " + cli::number_text(config_.start_timeout_s) +
                               " s on domain " + std::to_string(config_.domain) + ":" +
                               missing.str() + discovery_report());
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

std::string WorldLink::discovery_report() const {
  // What the world's participant discovered, so a failed start tells a participant that
  // was never seen (SPDP), an endpoint never announced or lost (SEDP) and an endpoint
  // announced but not matched apart.
  std::map<std::string, std::string> names;  // GUID prefix (hex, no dots) -> name
  for (const comm::PeerInfo& p : participant_.peers()) {
    std::string hex;
    for (char c : p.guid_prefix)
      if (c != '.') hex += c;
    names[hex] = p.name;
  }
  std::ostringstream out;
  out << "\n  discovered " << names.size() << " participant(s):";
  const auto endpoints = participant_.remote_endpoints();
  for (const auto& [hex, name] : names) {
    out << "\n    " << name << ":";
    for (const comm::RemoteEndpoint& e : endpoints) {
      std::string prefix;
      for (char c : e.guid.substr(0, e.guid.find('|')))
        if (c != '.') prefix += c;
      if (prefix == hex) out << " " << (e.writer ? "writes " : "reads ") << e.topic << ";";
    }
  }
  const auto named = [&](const std::vector<std::string>& prefixes) {
    std::string list;
    for (const std::string& p : prefixes) {
      const auto it = names.find(p);
      list += (list.empty() ? "" : ", ") + (it == names.end() ? p : it->second);
    }
    return list.empty() ? std::string("none") : list;
  };
  if (batch_)
    out << "\n  matched on " << batch_->topic() << ": " << named(batch_->matched_participants());
  for (std::size_t i = 0; i < size(); ++i) {
    out << "\n  matched on ";
    if (!batch_)
      out << states_[i].topic() << ": " << named(states_[i].matched_participants()) << "; on ";
    out << commands_[i].topic() << ": " << named(commands_[i].matched_participants());
  }
  return out.str();
}

void WorldLink::publish_states(const World& world, std::uint64_t k) {
  const bool noisy = config_.noise_pos_m > 0.0 || config_.noise_psi_rad > 0.0;
  const auto s = world.states();
  if (batch_) {
    last_batch_.seq(k);
    last_batch_.sim_time(world.time());
    last_batch_.states().clear();
  }
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (removed_[i]) continue;
    twr::RobotState msg;
    msg.id(static_cast<std::uint32_t>(s[i].id));
    msg.seq(k);
    msg.sim_time(world.time());
    core::Posture p = s[i].pose;
    if (noisy) {
      p.x += config_.noise_pos_m * noise_.next();
      p.y += config_.noise_pos_m * noise_.next();
      p.psi = core::wrap_angle(p.psi + config_.noise_psi_rad * noise_.next());
    }
    msg.x(p.x);
    msg.y(p.y);
    msg.psi(p.psi);
    msg.u(s[i].velocity.u);
    msg.r(s[i].velocity.r);
    last_states_[i] = msg;
    if (batch_) {
      last_batch_.states().push_back(msg);
      continue;
    }
    last_states_[i].stamp_ns(comm::monotonic_ns());
    states_[i].write(last_states_[i]);
  }
  if (batch_) write_batch();
}

void WorldLink::write_batch() {
  // One stamp for the batch and every entry: the time of its one write.
  const std::int64_t now = comm::monotonic_ns();
  last_batch_.stamp_ns(now);
  for (twr::RobotState& e : last_batch_.states()) e.stamp_ns(now);
  batch_->write(last_batch_);
  // The per-robot topics, for a tool or a monitor without --state-batch: only those with a
  // matched reader, after the batch the convoy waits for (no reader: no write, no wake).
  for (std::size_t i = 0; i < states_.size(); ++i) {
    if (removed_[i] || states_[i].matched() == 0) continue;
    last_states_[i].stamp_ns(comm::monotonic_ns());
    states_[i].write(last_states_[i]);
  }
}

void WorldLink::republish_states() {
  if (batch_) return write_batch();
  for (std::size_t i = 0; i < last_states_.size(); ++i) {
    last_states_[i].stamp_ns(comm::monotonic_ns());
    states_[i].write(last_states_[i]);
  }
}

void WorldLink::publish_world_status(twr::WorldStatus& status) {
  if (status.robots().empty()) {
    status.robots().resize(size());
    for (std::size_t i = 0; i < size(); ++i)
      status.robots()[i].id(static_cast<std::uint32_t>(config_.robots[i].id));
  }
  {
    std::lock_guard lock(guards_mutex_);
    guard::DropCounts all;
    for (std::size_t i = 0; i < guards_.size(); ++i) {
      if (i < status.robots().size()) status.robots()[i].cmd_drops(guards_[i].drops().total);
      if (i != last_dropped_) all = guard::DropCounts::merged(all, guards_[i].drops());
    }
    all = guard::DropCounts::merged(all,
                                    guards_[last_dropped_].drops());  // its last drop is the newest
    guard::to_idl(all, commands_[last_dropped_].topic().c_str(), status.cmd_drops());
  }
  status_.write(status);
}

void WorldLink::count_rule_drop(std::size_t i, twr::DropReason reason, std::uint64_t seq) {
  std::lock_guard lock(guards_mutex_);
  guards_[i].count_drop(reason, seq, 0);
  last_dropped_ = i;
}

std::uint64_t WorldLink::command_drops() const {
  std::lock_guard lock(guards_mutex_);
  std::uint64_t n = 0;
  for (const guard::CommandGuard& g : guards_) n += g.drops().total;
  return n;
}

void WorldLink::record(const World& world,
                       const std::vector<std::optional<core::PostureError>>& errors,
                       const std::function<std::string(std::size_t)>& extra) {
  if (!record_) return;
  const auto s = world.states();
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (removed_[i]) continue;
    const Row row{world.time(), s[i].id, config_.robots[i].target, s[i].pose, s[i].velocity,
                  errors[i]};
    write_csv_row(record_.get(), row, extra ? extra(i) : std::string());
  }
  record_last_t_ = world.time();
  if (std::ferror(record_.get()) != 0) {  // a write stdio made for these rows failed
    fail_record(world.time(), errno);
    return;
  }
  // At least every kRecordFlushNs of wall time the rows reach the file: a world killed
  // loses no more than that (and a reader sees its rows while it runs).
  const std::int64_t now = comm::monotonic_ns();
  if (now - record_flushed_ns_ >= kRecordFlushNs) {
    flush_record(world.time());
    record_flushed_ns_ = now;
  }
}

void WorldLink::flush_record(double t) {
  errno = 0;
  if (std::fflush(record_.get()) != 0 || std::ferror(record_.get()) != 0) {
    fail_record(t, errno);
    return;
  }
  const off_t at = ftello(record_.get());  // flushed: the file holds every row up to t
  if (at >= 0) record_good_bytes_ = static_cast<std::uintmax_t>(at);
  record_good_t_ = t;
}

void WorldLink::fail_record(double t, int error) {
  char what[160];
  std::snprintf(what, sizeof what, " at t = %.3f s", t);
  char held[96] = "no row";
  if (record_good_t_ >= 0.0) std::snprintf(held, sizeof held, "the rows up to t = %.3f s", record_good_t_);
  record_error_ = "--record: writing '" + config_.record_path + "' failed" + (t >= 0.0 ? what : "") +
                  ": " + (error != 0 ? std::strerror(error) : "write error") + " (errno " +
                  std::to_string(error) + "); it holds " + held + ", nothing after";
  std::fprintf(stderr, "twr-sim: error: %s; the run goes on unrecorded\n", record_error_.c_str());
  std::fflush(stderr);
  record_.reset();  // what its close still writes is cut off with the rest
  std::error_code ec;
  std::filesystem::resize_file(config_.record_path, record_good_bytes_, ec);
}

void WorldLink::remove_robot(std::size_t i, twr::RunState state) {
  if (removed_[i]) return;
  removed_[i] = 1;
  const int id = config_.robots[i].id, target = config_.robots[i].target;
  for (ScenarioRobot& r : config_.robots) {
    if (r.target == id) r.target = target;  // the chain closes over the gap
  }
  publish_roster(state, "robot " + std::to_string(id) + " left the world");
}

std::string WorldLink::finish() {
  roster_.wait_for_acknowledgments(std::chrono::seconds(2));
  status_.wait_for_acknowledgments(std::chrono::milliseconds(500));
  if (record_) flush_record(record_last_t_);
  if (record_) {
    errno = 0;
    if (std::fclose(record_.release()) != 0) {
      record_error_ = "--record: closing '" + config_.record_path + "' failed: " +
                      std::strerror(errno) + " (errno " + std::to_string(errno) + ")";
    }
  }
  return record_error_;
}

}  // namespace twr::sim
