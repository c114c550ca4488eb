#include "sim_world/live_world.hpp"

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <limits>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include "cli/shutdown.hpp"
#include "cli/text.hpp"
#include "core/latency.hpp"
#include "sim_world/command_slot.hpp"
#include "sim_world/world_link.hpp"

namespace twr::sim {
namespace {

using Clock = std::chrono::steady_clock;

// The lockstep state machine. The thread that delivers the last answer of step k (a DDS
// listener thread) records the step, integrates and publishes state k + 1 right away: no
// hand-off to another thread per step. The main thread only re-sends a stalled step and
// watches for silent robots.
class Stepper {
 public:
  Stepper(const LiveConfig& c, World& world) : c_(c), world_(world), n_(c.robots.size()) {
    answer_.resize(n_);
    last_heard_.assign(n_, Clock::now());
    applied_.resize(n_);
    errors_.resize(n_);
    proximity_ = {std::numeric_limits<double>::infinity(), 0.0, -1, -1};
  }

  void deliver(std::size_t i, const twr::VelocityCommand& cmd, std::int64_t received_ns) {
    std::lock_guard lock(mutex_);
    last_heard_[i] = Clock::now();
    if (link_ == nullptr || done_ || cmd.state_seq() != k_ || answer_[i]) return;  // stale or duplicate
    answer_[i] = cmd;
    loop_.add(static_cast<double>(received_ns - cmd.state_stamp_ns()) * 1e-3);
    cmd_hop_.add(static_cast<double>(received_ns - cmd.stamp_ns()) * 1e-3);
    if (++answered_ == n_) advance_locked();
  }

  void start(WorldLink& link) {
    std::lock_guard lock(mutex_);
    link_ = &link;
    track_proximity(world_.states(), world_.time(), proximity_);
    step_start_ = Clock::now();
    link_->publish_states(world_, k_);
  }

  // Main thread: waits up to `period` for the run to end; re-sends a step that has not
  // moved since the last call. Returns false once the run is over; sets `abort_reason`
  // for a silent robot.
  bool watch(std::chrono::duration<double> period, std::string& abort_reason, std::uint64_t& resends) {
    std::unique_lock lock(mutex_);
    const std::uint64_t seen = k_;
    if (cv_.wait_for(lock, period, [&] { return done_; })) return false;
    if (cli::shutdown_requested()) {
      done_ = true;
      return false;
    }
    if (k_ != seen) return true;  // moving
    const auto silence = std::chrono::duration<double>(c_.silence_timeout_s);
    for (std::size_t i = 0; i < n_; ++i) {
      if (!answer_[i] && Clock::now() - std::max(last_heard_[i], step_start_) > silence) {
        abort_reason = link_->robot_label(i) + " answered no state for " +
                       cli::number_text(c_.silence_timeout_s) + " s (step " + std::to_string(k_) + ")";
        done_ = true;
        return false;
      }
    }
    link_->republish_states();  // best-effort may have lost state k somewhere
    ++resends;
    return true;
  }

  void fill(LiveSummary& s) {
    std::lock_guard lock(mutex_);
    s.steps = last_recorded_;
    s.proximity = proximity_;
    s.loop = percentiles(loop_);
    s.cmd_hop = percentiles(cmd_hop_);
  }
  std::uint64_t step() {
    std::lock_guard lock(mutex_);
    return k_;
  }

 private:
  void advance_locked() {
    for (std::size_t i = 0; i < n_; ++i) {
      const twr::VelocityCommand& cmd = *answer_[i];
      applied_[i] = commanded_velocity(cmd);
      errors_[i].reset();
      if (cmd.has_error()) errors_[i] = core::PostureError{cmd.x_e(), cmd.y_e(), cmd.psi_e()};
      answer_[i].reset();
    }
    answered_ = 0;
    link_->record(world_, errors_);
    last_recorded_ = k_;
    if (c_.steps != 0 && k_ == c_.steps) {
      done_ = true;
      cv_.notify_all();
      return;
    }
    world_.step(applied_);
    ++k_;
    track_proximity(world_.states(), world_.time(), proximity_);
    step_start_ = Clock::now();
    link_->publish_states(world_, k_);
    const auto tick = static_cast<std::int64_t>(std::floor(world_.time() * 10.0 + 1e-9));
    if (tick != status_tick_) {  // world status (the command drops) at 10 Hz of sim time
      status_tick_ = tick;
      publish_status_locked();
    }
  }

 public:
  // The world status of the current step: seq, sim time and the command drops.
  void publish_status_locked() {
    twr::WorldStatus status;
    status.seq(k_);
    status.sim_time(world_.time());
    link_->publish_world_status(status);
  }
  void publish_status() {
    std::lock_guard lock(mutex_);
    if (link_ != nullptr) publish_status_locked();
  }

 private:
  const LiveConfig& c_;
  World& world_;
  const std::size_t n_;
  std::mutex mutex_;
  std::condition_variable cv_;
  WorldLink* link_ = nullptr;
  std::uint64_t k_ = 0, last_recorded_ = 0;
  std::int64_t status_tick_ = -1;
  bool done_ = false;
  std::vector<std::optional<twr::VelocityCommand>> answer_;
  std::vector<Clock::time_point> last_heard_;
  Clock::time_point step_start_;
  std::size_t answered_ = 0;
  std::vector<std::optional<core::Velocity>> applied_;
  std::vector<std::optional<core::PostureError>> errors_;
  core::LatencyHistogram loop_;     // state stamp -> command received [us]
  core::LatencyHistogram cmd_hop_;  // command stamp -> command received [us]
  Proximity proximity_;
};


}  // namespace

LiveSummary::Percentiles percentiles(const core::LatencyHistogram& h) {
  return {h.count(), h.percentile(0.5), h.percentile(0.9), h.percentile(0.99), h.percentile(0.999),
          h.max()};
}

LiveSummary run_lockstep_world(const LiveConfig& c) {
  if (c.robots.empty()) throw std::invalid_argument("the world has no robots");
  std::vector<RobotBody> bodies;
  for (const ScenarioRobot& r : c.robots) bodies.push_back({r.id, r.start, c.limits});
  World world(std::move(bodies), c.dt);
  Stepper stepper(c, world);
  WorldLink link(c, /*lockstep=*/true,
                 [&stepper](std::size_t i, const twr::VelocityCommand& cmd, std::int64_t t) {
                   stepper.deliver(i, cmd, t);
                 });
  link.publish_roster(twr::RUN_STARTING, "");
  LiveSummary summary;
  if (!link.wait_for_discovery()) {
    summary.interrupted = true;
    return summary;
  }
  link.publish_roster(twr::RUN_ACTIVE, "");

  const auto loop_start = Clock::now();
  auto next_progress = loop_start + std::chrono::seconds(2);
  std::string abort_reason;
  stepper.start(link);
  while (stepper.watch(std::chrono::duration<double>(c.resend_period_s), abort_reason,
                       summary.resends)) {
    if (c.progress && Clock::now() > next_progress) {
      const double wall = std::chrono::duration<double>(Clock::now() - loop_start).count();
      const std::uint64_t k = stepper.step();
      std::fprintf(stderr, "twr-sim: step %llu%s, %.0f steps/s\n",
                   static_cast<unsigned long long>(k),
                   c.steps ? (" of " + std::to_string(c.steps)).c_str() : "",
                   static_cast<double>(k) / wall);
      next_progress += std::chrono::seconds(2);
    }
  }
  summary.wall_s = std::chrono::duration<double>(Clock::now() - loop_start).count();
  summary.interrupted = cli::shutdown_requested();
  stepper.fill(summary);
  stepper.publish_status();  // the final command drops
  summary.cmd_drops = link.command_drops();
  summary.collision = summary.proximity.min_distance < 2.0 * c.robot_radius;
  const bool aborted = !abort_reason.empty();
  link.publish_roster(aborted ? twr::RUN_ABORTED : twr::RUN_FINISHED,
                      aborted ? abort_reason
                              : (summary.interrupted ? "stopped by a signal" : "finished"));
  link.finish();
  if (aborted) throw std::runtime_error(abort_reason);
  return summary;
}

}  // namespace twr::sim
