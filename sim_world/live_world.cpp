#include "sim_world/live_world.hpp"

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "cli/shutdown.hpp"
#include "comm/clock.hpp"
#include "comm/participant.hpp"
#include "comm/reader.hpp"
#include "comm/topics.hpp"
#include "comm/writer.hpp"

namespace twr::sim {
namespace {

using Clock = std::chrono::steady_clock;

// A duration for a message: "5", "0.25" (no trailing zeros).
std::string seconds(double s) {
  std::ostringstream out;
  out << s;
  return out.str();
}

// Commands answering the current step, filled on the DDS listener thread.
struct Inbox {
  std::mutex mutex;
  std::condition_variable cv;
  std::uint64_t step = 0;
  std::vector<std::optional<twr::VelocityCommand>> answer;  // per robot index
  std::vector<Clock::time_point> last_heard;                // per robot index
  std::size_t answered = 0;
  std::uint64_t ignored = 0;  // stale or duplicate commands

  void deliver(std::size_t i, const twr::VelocityCommand& cmd) {
    std::lock_guard lock(mutex);
    last_heard[i] = Clock::now();
    if (cmd.state_seq() != step || answer[i]) {
      ++ignored;
      return;
    }
    answer[i] = cmd;
    if (++answered == answer.size()) cv.notify_one();
  }
};

twr::Roster make_roster(const LiveConfig& c, twr::RunState state, std::uint64_t final_seq,
                        const std::string& detail) {
  twr::Roster roster;
  for (const ScenarioRobot& r : c.robots) {
    twr::RosterEntry e;
    e.id(static_cast<std::uint32_t>(r.id));
    e.role(r.target < 0 ? twr::LEADER : twr::FOLLOWER);
    e.target(r.target);
    roster.robots().push_back(e);
  }
  roster.dt(c.dt);
  roster.lockstep(true);
  roster.epoch(1);
  roster.state(state);
  roster.final_seq(final_seq);
  roster.detail(detail.substr(0, 127));
  return roster;
}

std::string robot_label(const ScenarioRobot& r) {
  return r.target < 0 ? "robot " + std::to_string(r.id) + " (leader)"
                      : "robot " + std::to_string(r.id) + " (follower of " +
                            std::to_string(r.target) + ")";
}

}  // namespace

LiveSummary run_lockstep_world(const LiveConfig& c) {
  if (c.robots.empty()) throw std::invalid_argument("the world has no robots");
  std::vector<RobotBody> bodies;
  std::map<int, std::size_t> index;
  for (const ScenarioRobot& r : c.robots) {
    index[r.id] = bodies.size();
    bodies.push_back({r.id, r.start, c.limits});
  }
  // Readers expected on each state topic: the robot itself and every follower of it.
  std::vector<int> state_readers(c.robots.size(), 1);
  for (const ScenarioRobot& r : c.robots) {
    if (r.target < 0) continue;
    const auto it = index.find(r.target);
    if (it == index.end()) {
      throw std::invalid_argument("robot " + std::to_string(r.id) + " tracks unknown robot " +
                                  std::to_string(r.target));
    }
    ++state_readers[it->second];
  }
  World world(std::move(bodies), c.dt);

  std::unique_ptr<std::FILE, int (*)(std::FILE*)> record(nullptr, &std::fclose);
  if (!c.record_path.empty()) {
    record.reset(std::fopen(c.record_path.c_str(), "w"));
    if (!record) throw std::runtime_error("--record: cannot open '" + c.record_path + "'");
    std::fprintf(record.get(), "%s\n", kCsvHeader);
  }

  comm::Participant participant(c.domain, "twr-sim", c.transport);
  comm::Writer<twr::Roster> roster_writer(participant, comm::roster_topic(), comm::kRosterProfile);
  roster_writer.write(make_roster(c, twr::RUN_STARTING, c.steps, ""));

  const std::size_t n = c.robots.size();
  Inbox inbox;
  inbox.answer.resize(n);
  inbox.last_heard.assign(n, Clock::now());
  std::vector<comm::Writer<twr::RobotState>> states;
  std::vector<comm::Reader<twr::VelocityCommand>> commands;
  states.reserve(n);
  commands.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto id = static_cast<std::uint32_t>(c.robots[i].id);
    states.emplace_back(participant, comm::state_topic(id), comm::kStateProfile);
    commands.emplace_back(participant, comm::cmd_topic(id), comm::kCmdProfile,
                          comm::ReaderOptions{},
                          [&inbox, i](const twr::VelocityCommand& cmd) { inbox.deliver(i, cmd); });
  }

  // Wait until every endpoint has matched.
  const auto start_deadline =
      Clock::now() + std::chrono::duration<double>(c.start_timeout_s);
  for (;;) {
    std::ostringstream missing;
    for (std::size_t i = 0; i < n; ++i) {
      if (commands[i].matched() < 1) {
        missing << "\n  " << robot_label(c.robots[i]) << ": no writer on " << commands[i].topic();
      }
      if (states[i].matched() < state_readers[i]) {
        missing << "\n  " << robot_label(c.robots[i]) << ": " << states[i].matched() << " of "
                << state_readers[i] << " readers on " << states[i].topic();
      }
    }
    if (missing.str().empty()) break;
    if (cli::shutdown_requested()) return {0, 0.0, 0, {}, false, true};
    if (Clock::now() > start_deadline) {
      throw std::runtime_error("discovery incomplete after " + seconds(c.start_timeout_s) +
                               " s on domain " + std::to_string(c.domain) + ":" +
                               missing.str());
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  roster_writer.write(make_roster(c, twr::RUN_ACTIVE, c.steps, ""));

  LiveSummary summary;
  summary.proximity = {std::numeric_limits<double>::infinity(), 0.0, -1, -1};
  const auto resend = std::chrono::duration<double>(c.resend_period_s);
  const auto silence = std::chrono::duration<double>(c.silence_timeout_s);
  const auto loop_start = Clock::now();
  auto next_progress = loop_start + std::chrono::seconds(2);
  std::vector<std::optional<core::Velocity>> applied(n);
  std::string abort_reason;

  auto publish_states = [&](std::uint64_t k) {
    const auto s = world.states();
    for (std::size_t i = 0; i < n; ++i) {
      twr::RobotState msg;
      msg.id(static_cast<std::uint32_t>(s[i].id));
      msg.seq(k);
      msg.sim_time(world.time());
      msg.x(s[i].pose.x);
      msg.y(s[i].pose.y);
      msg.psi(s[i].pose.psi);
      msg.u(s[i].velocity.u);
      msg.r(s[i].velocity.r);
      msg.stamp_ns(comm::monotonic_ns());
      states[i].write(msg);
    }
  };

  for (std::uint64_t k = 0;; ++k) {
    track_proximity(world.states(), world.time(), summary.proximity);
    {
      std::lock_guard lock(inbox.mutex);
      inbox.step = k;
      inbox.answered = 0;
      for (auto& a : inbox.answer) a.reset();
    }
    publish_states(k);
    std::unique_lock lock(inbox.mutex);
    const auto step_start = Clock::now();
    while (inbox.answered < n) {
      if (inbox.cv.wait_for(lock, resend, [&] { return inbox.answered == n; })) break;
      if (cli::shutdown_requested()) break;
      for (std::size_t i = 0; i < n; ++i) {
        if (!inbox.answer[i] && Clock::now() - std::max(inbox.last_heard[i], step_start) > silence) {
          abort_reason = robot_label(c.robots[i]) + " answered no state for " +
                         seconds(c.silence_timeout_s) + " s (step " + std::to_string(k) + ")";
        }
      }
      if (!abort_reason.empty()) break;
      lock.unlock();
      publish_states(k);  // best-effort may have lost state k somewhere
      ++summary.resends;
      lock.lock();
    }
    if (inbox.answered < n) break;  // interrupted or aborted
    for (std::size_t i = 0; i < n; ++i) {
      const twr::VelocityCommand& cmd = *inbox.answer[i];
      applied[i] = core::Velocity{cmd.u(), cmd.r()};
    }
    lock.unlock();
    if (record) {
      const auto s = world.states();
      for (std::size_t i = 0; i < n; ++i) {
        const twr::VelocityCommand& cmd = *inbox.answer[i];
        std::optional<core::PostureError> e;
        if (cmd.has_error()) e = core::PostureError{cmd.x_e(), cmd.y_e(), cmd.psi_e()};
        write_csv_row(record.get(),
                      Row{world.time(), s[i].id, c.robots[i].target, s[i].pose, s[i].velocity, e});
      }
    }
    summary.steps = k;
    if (c.steps != 0 && k == c.steps) break;
    world.step(applied);
    if (c.progress && Clock::now() > next_progress) {
      const double wall = std::chrono::duration<double>(Clock::now() - loop_start).count();
      std::fprintf(stderr, "twr-sim: step %llu%s, %.0f steps/s\n",
                   static_cast<unsigned long long>(k),
                   c.steps ? (" of " + std::to_string(c.steps)).c_str() : "",
                   static_cast<double>(k) / wall);
      next_progress += std::chrono::seconds(2);
    }
  }
  summary.wall_s = std::chrono::duration<double>(Clock::now() - loop_start).count();
  summary.interrupted = cli::shutdown_requested();
  summary.collision = summary.proximity.min_distance < 2.0 * c.robot_radius;

  const bool aborted = !abort_reason.empty();
  roster_writer.write(make_roster(c, aborted ? twr::RUN_ABORTED : twr::RUN_FINISHED, summary.steps,
                                  aborted ? abort_reason : "finished"));
  roster_writer.wait_for_acknowledgments(std::chrono::seconds(2));
  if (record && std::fflush(record.get()) != 0) {
    throw std::runtime_error("--record: writing '" + c.record_path + "' failed");
  }
  if (aborted) throw std::runtime_error(abort_reason);
  return summary;
}

}  // namespace twr::sim
