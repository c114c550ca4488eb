#include <time.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <mutex>
#include <stdexcept>

#include "cli/shutdown.hpp"
#include "comm/clock.hpp"
#include "core/latency.hpp"
#include "sim_world/command_slot.hpp"
#include "sim_world/live_world.hpp"
#include "sim_world/world_link.hpp"

namespace twr::sim {
namespace {

// The newest command of each robot, filled on the DDS listener thread.
struct Latest {
  std::mutex mutex;
  std::vector<CommandSlot> slot;   // per robot index
  core::LatencyHistogram loop;     // state stamp -> command received [us]
  core::LatencyHistogram cmd_hop;  // command stamp -> command received [us]

  void deliver(std::size_t i, const twr::VelocityCommand& c, std::int64_t t) {
    std::lock_guard lock(mutex);
    const bool first = !slot[i].cmd || slot[i].cmd->state_seq() != c.state_seq();
    if (!slot[i].offer(c, t)) return;  // out of order: keep newest
    if (c.mode() != twr::HOLD && first) {  // a first answer to a state
      loop.add(static_cast<double>(t - c.state_stamp_ns()) * 1e-3);
    }
    cmd_hop.add(static_cast<double>(t - c.stamp_ns()) * 1e-3);
  }
};

void sleep_until(std::int64_t deadline_ns) {
  timespec ts{static_cast<time_t>(deadline_ns / 1'000'000'000),
              static_cast<long>(deadline_ns % 1'000'000'000)};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
    if (cli::shutdown_requested()) return;
  }
}

}  // namespace

LiveSummary run_realtime_world(const LiveConfig& c) {
  if (c.robots.empty()) throw std::invalid_argument("the world has no robots");
  if (!(c.rate_hz > 0.0) || !std::isfinite(c.rate_hz)) {
    throw std::invalid_argument("rate must be finite and > 0 Hz (got " + std::to_string(c.rate_hz) + ")");
  }
  std::vector<RobotBody> bodies;
  for (const ScenarioRobot& r : c.robots) bodies.push_back({r.id, r.start, c.limits});
  const double dt = 1.0 / c.rate_hz;
  World world(std::move(bodies), dt);
  const std::size_t n = c.robots.size();

  Latest latest;
  latest.slot.resize(n);
  LiveConfig config = c;
  config.dt = dt;
  WorldLink link(config, /*lockstep=*/false,
                 [&latest](std::size_t i, const twr::VelocityCommand& cmd, std::int64_t t) {
                   latest.deliver(i, cmd, t);
                 });
  link.publish_roster(twr::RUN_STARTING, "");
  LiveSummary summary;
  summary.late_per_robot.assign(n, 0);
  if (!link.wait_for_discovery()) {
    summary.interrupted = true;
    return summary;
  }
  link.publish_roster(twr::RUN_ACTIVE, "");

  summary.proximity = {std::numeric_limits<double>::infinity(), 0.0, -1, -1};
  const auto period_ns = static_cast<std::int64_t>(std::llround(1e9 / c.rate_hz));
  const auto timeout_ns = static_cast<std::int64_t>(std::llround(c.cmd_timeout_s * 1e9));
  const std::int64_t t0 = comm::monotonic_ns();
  std::int64_t next_progress = t0 + 2'000'000'000;
  std::vector<std::optional<core::Velocity>> applied(n);
  std::vector<std::optional<core::PostureError>> errors(n);
  std::vector<std::optional<std::uint64_t>> answered(n);
  std::vector<char> late(n, 0), braking(n, 0);
  std::vector<std::int64_t> received(n, 0);  // copy of latest.received_ns, taken under its lock
  std::int64_t status_tick = -1;
  twr::WorldStatus status;
  status.robots().resize(n);

  link.publish_states(world, 0);
  const auto remove_after_ns = static_cast<std::int64_t>(std::llround(c.remove_after_s * 1e9));
  std::vector<BodyState> present;  // the robots still in the world, for the collision check
  for (std::uint64_t k = 0;; ++k) {
    present.clear();
    for (std::size_t i = 0; i < n; ++i) {
      if (!link.removed(i)) present.push_back(world.states()[i]);
    }
    track_proximity(present, world.time(), summary.proximity);
    // Step k + 1 is due at t0 + (k + 1) period.
    const std::int64_t due = t0 + static_cast<std::int64_t>(k + 1) * period_ns;
    sleep_until(due);
    if (cli::shutdown_requested()) break;
    const std::int64_t now = comm::monotonic_ns();
    const double lateness_us = static_cast<double>(now - due) * 1e-3;
    if (now - due > period_ns) ++summary.overruns;  // woke more than a period after the deadline
    summary.max_lateness_us = std::max(summary.max_lateness_us, lateness_us);
    {
      std::lock_guard lock(latest.mutex);
      for (std::size_t i = 0; i < n; ++i) {
        const auto& cmd = latest.slot[i].cmd;
        received[i] = latest.slot[i].received_ns;
        // Late: the answer to state k was not in when step k + 1 was due (not: when this
        // thread woke up, which may be later).
        late[i] = !cmd || cmd->state_seq() != k || received[i] > due;
        if (late[i]) ++summary.late_per_robot[i];
        braking[i] = !cmd || now - received[i] > timeout_ns;
        if (remove_after_ns > 0 && cmd && now - received[i] > remove_after_ns && !link.removed(i)) {
          link.remove_robot(i, twr::RUN_ACTIVE);
          std::fprintf(stderr, "twr-sim: %s left the world: no command for %.1f s\n", link.robot_label(i).c_str(),
                       c.remove_after_s);
        }
        answered[i] = cmd ? std::optional(cmd->state_seq()) : std::nullopt;
        errors[i].reset();
        if (braking[i]) {
          applied[i] = core::Velocity{};  // brake at the wheels' acceleration limit
          ++summary.braking_steps;
        } else {
          applied[i] = commanded_velocity(*cmd);
          if (cmd->has_error()) errors[i] = core::PostureError{cmd->x_e(), cmd->y_e(), cmd->psi_e()};
        }
      }
    }
    link.record(world, errors, [&](std::size_t i) {
      return (answered[i] ? std::to_string(*answered[i]) : std::string()) + "," +
             (late[i] ? "1" : "0") + "," + (braking[i] ? "1" : "0");
    });
    summary.steps = k;
    if (c.steps != 0 && k == c.steps) break;
    world.step(applied);
    link.publish_states(world, k + 1);

    const auto tick = static_cast<std::int64_t>(std::floor(world.time() * 10.0 + 1e-9));
    if (tick != status_tick) {  // world status at 10 Hz of sim time
      status_tick = tick;
      std::uint64_t total_late = 0;
      for (std::size_t i = 0; i < n; ++i) {
        twr::RobotLink& r = status.robots()[i];
        r.id(static_cast<std::uint32_t>(c.robots[i].id));
        r.answered_seq(answered[i].value_or(0));
        r.late_steps(summary.late_per_robot[i]);
        r.braking(braking[i] != 0);
        r.cmd_age_ms(received[i] ? static_cast<double>(now - received[i]) * 1e-6 : -1.0);
        total_late += summary.late_per_robot[i];
      }
      status.seq(k + 1);
      status.sim_time(world.time());
      status.rate_hz(c.rate_hz);
      status.late_steps(total_late);
      status.overruns(summary.overruns);
      status.max_lateness_us(summary.max_lateness_us);
      {
        std::lock_guard lock(latest.mutex);
        status.loop_p50_us(latest.loop.percentile(0.5));
        status.loop_p99_us(latest.loop.percentile(0.99));
      }
      link.publish_world_status(status);
    }
    if (c.progress && now > next_progress) {
      std::uint64_t total_late = 0;
      for (auto l : summary.late_per_robot) total_late += l;
      std::fprintf(stderr, "twr-sim: t = %.1f s, %llu late steps, %llu overruns\n", world.time(),
                   static_cast<unsigned long long>(total_late),
                   static_cast<unsigned long long>(summary.overruns));
      next_progress += 2'000'000'000;
    }
  }
  link.publish_world_status(status);  // the final command drops
  summary.wall_s = static_cast<double>(comm::monotonic_ns() - t0) * 1e-9;
  summary.interrupted = cli::shutdown_requested();
  summary.collision = summary.proximity.min_distance < 2.0 * c.robot_radius;
  for (auto l : summary.late_per_robot) summary.late_steps += l;
  summary.cmd_drops = link.command_drops();
  {
    std::lock_guard lock(latest.mutex);
    summary.loop = percentiles(latest.loop);
    summary.cmd_hop = percentiles(latest.cmd_hop);
  }
  link.publish_roster(twr::RUN_FINISHED, summary.interrupted ? "stopped by a signal" : "finished");
  link.finish();
  return summary;
}

}  // namespace twr::sim
