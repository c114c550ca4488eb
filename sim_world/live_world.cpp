#include "sim_world/live_world.hpp"

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <limits>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include "cli/shutdown.hpp"
#include "core/latency.hpp"
#include "sim_world/world_link.hpp"

namespace twr::sim {
namespace {

using Clock = std::chrono::steady_clock;

// Commands answering the current step, filled on the DDS listener thread.
struct Inbox {
  std::mutex mutex;
  std::condition_variable cv;
  std::uint64_t step = 0;
  std::vector<std::optional<twr::VelocityCommand>> answer;  // per robot index
  std::vector<Clock::time_point> last_heard;                // per robot index
  std::size_t answered = 0;
  core::LatencyHistogram loop;  // state stamp -> command received [us]

  void deliver(std::size_t i, const twr::VelocityCommand& cmd, std::int64_t received_ns) {
    std::lock_guard lock(mutex);
    last_heard[i] = Clock::now();
    if (cmd.state_seq() != step || answer[i]) return;  // stale or duplicate
    answer[i] = cmd;
    loop.add(static_cast<double>(received_ns - cmd.state_stamp_ns()) * 1e-3);
    if (++answered == answer.size()) cv.notify_one();
  }
};

std::string seconds(double s) {
  std::ostringstream out;
  out << s;
  return out.str();
}

}  // namespace

LiveSummary run_lockstep_world(const LiveConfig& c) {
  if (c.robots.empty()) throw std::invalid_argument("the world has no robots");
  std::vector<RobotBody> bodies;
  for (const ScenarioRobot& r : c.robots) bodies.push_back({r.id, r.start, c.limits});
  World world(std::move(bodies), c.dt);

  const std::size_t n = c.robots.size();
  Inbox inbox;
  inbox.answer.resize(n);
  inbox.last_heard.assign(n, Clock::now());
  WorldLink link(c, /*lockstep=*/true,
                 [&inbox](std::size_t i, const twr::VelocityCommand& cmd, std::int64_t t) {
                   inbox.deliver(i, cmd, t);
                 });
  link.publish_roster(twr::RUN_STARTING, "");
  LiveSummary summary;
  if (!link.wait_for_discovery()) {
    summary.interrupted = true;
    return summary;
  }
  link.publish_roster(twr::RUN_ACTIVE, "");

  summary.proximity = {std::numeric_limits<double>::infinity(), 0.0, -1, -1};
  const auto resend = std::chrono::duration<double>(c.resend_period_s);
  const auto silence = std::chrono::duration<double>(c.silence_timeout_s);
  const auto loop_start = Clock::now();
  auto next_progress = loop_start + std::chrono::seconds(2);
  std::vector<std::optional<core::Velocity>> applied(n);
  std::vector<std::optional<core::PostureError>> errors(n);
  std::string abort_reason;

  for (std::uint64_t k = 0;; ++k) {
    track_proximity(world.states(), world.time(), summary.proximity);
    {
      std::lock_guard lock(inbox.mutex);
      inbox.step = k;
      inbox.answered = 0;
      for (auto& a : inbox.answer) a.reset();
    }
    link.publish_states(world, k);
    std::unique_lock lock(inbox.mutex);
    const auto step_start = Clock::now();
    while (inbox.answered < n) {
      if (inbox.cv.wait_for(lock, resend, [&] { return inbox.answered == n; })) break;
      if (cli::shutdown_requested()) break;
      for (std::size_t i = 0; i < n && abort_reason.empty(); ++i) {
        if (!inbox.answer[i] && Clock::now() - std::max(inbox.last_heard[i], step_start) > silence) {
          abort_reason = link.robot_label(i) + " answered no state for " +
                         seconds(c.silence_timeout_s) + " s (step " + std::to_string(k) + ")";
        }
      }
      if (!abort_reason.empty()) break;
      lock.unlock();
      link.publish_states(world, k);  // best-effort may have lost state k somewhere
      ++summary.resends;
      lock.lock();
    }
    if (inbox.answered < n) break;  // interrupted or aborted
    for (std::size_t i = 0; i < n; ++i) {
      const twr::VelocityCommand& cmd = *inbox.answer[i];
      applied[i] = core::Velocity{cmd.u(), cmd.r()};
      errors[i].reset();
      if (cmd.has_error()) errors[i] = core::PostureError{cmd.x_e(), cmd.y_e(), cmd.psi_e()};
    }
    lock.unlock();
    link.record(world, errors);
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
  {
    std::lock_guard lock(inbox.mutex);
    summary.loop_p50_us = inbox.loop.percentile(0.5);
    summary.loop_p99_us = inbox.loop.percentile(0.99);
    summary.loop_max_us = inbox.loop.max();
  }
  const bool aborted = !abort_reason.empty();
  link.publish_roster(aborted ? twr::RUN_ABORTED : twr::RUN_FINISHED,
                      aborted ? abort_reason : "finished");
  link.finish();
  if (aborted) throw std::runtime_error(abort_reason);
  return summary;
}

}  // namespace twr::sim
