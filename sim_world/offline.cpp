#include "sim_world/offline.hpp"

#include <cmath>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

#include "core/delayed_follower.hpp"
#include "protocol/world_loop.hpp"

namespace twr::sim {

Scenario paper_scenario(int followers) {
  if (followers < 1) {
    throw std::invalid_argument("followers must be >= 1 (got " + std::to_string(followers) + ")");
  }
  Scenario s;
  s.name = "paper";
  s.duration = core::kPaperDuration;
  s.spacing = {0.0, 0.0, core::SpacingPolicy::kPathDelay};
  s.robot_radius = 0.0;  // A converges onto B's posture itself: point robots, no collisions
  s.robots.push_back({0, -1, {0.0, 0.0, 0.0}});  // B, eq. (31)
  for (int i = 1; i <= followers; ++i) {
    s.robots.push_back({i, i - 1, {-0.5 * i, 1.0 * i, core::kPi / 2.0}});  // A for i = 1
  }
  return s;
}

Scenario line_scenario(int followers, double spacing_m, core::LeaderProfile::Shape profile,
                       double duration, core::Spacing spacing) {
  if (followers < 1) {
    throw std::invalid_argument("followers must be >= 1 (got " + std::to_string(followers) + ")");
  }
  Scenario s;
  s.name = "line";
  s.duration = duration;
  s.profile = std::move(profile);
  s.spacing = spacing;
  s.robots.push_back({0, -1, {0.0, 0.0, 0.0}});
  for (int i = 1; i <= followers; ++i) s.robots.push_back({i, i - 1, {-spacing_m * i, 0.0, 0.0}});
  return s;
}

core::SafetyConfig safety_config(const Scenario& scenario) {
  core::SafetyConfig c;
  c.enabled = scenario.safety;
  c.min_gap = scenario.safety_min_gap;
  c.robot_radius = scenario.robot_radius;
  c.own_brake = c.target_brake = scenario.limits.max_wheel_accel;
  return c;
}

core::DriveLimits drive_limits(const WheelLimits& limits) {
  return {limits.max_wheel_speed, limits.max_wheel_accel};
}

void track_proximity(std::span<const BodyState> states, double t, Proximity& p) {
  for (std::size_t i = 0; i < states.size(); ++i) {
    for (std::size_t j = i + 1; j < states.size(); ++j) {
      const double d = std::hypot(states[i].pose.x - states[j].pose.x,
                                  states[i].pose.y - states[j].pose.y);
      if (d < p.min_distance) p = {d, t, states[i].id, states[j].id};
    }
  }
}

Proximity run_offline(const Scenario& scenario, const core::ControllerSpec& controller,
                      const OfflineOptions& options, const std::function<void(const Row&)>& sink) {
  const double duration = options.duration.value_or(scenario.duration);
  if (!(duration >= 0.0) || !std::isfinite(duration)) {
    std::ostringstream msg;
    msg << "duration must be finite and >= 0 (got " << duration << ")";
    throw std::invalid_argument(msg.str());
  }
  if (scenario.robots.empty()) throw std::invalid_argument("scenario has no robots");
  std::vector<RobotBody> bodies;
  std::map<int, std::size_t> index;
  for (const ScenarioRobot& r : scenario.robots) {
    index[r.id] = bodies.size();
    bodies.push_back({r.id, r.start, scenario.limits});
  }
  std::vector<std::size_t> target(scenario.robots.size(), 0);
  std::vector<core::DelayedFollower> followers;
  const core::Tracker tracker(controller, options.tracker);
  for (std::size_t i = 1; i < scenario.robots.size(); ++i) {
    const auto it = index.find(scenario.robots[i].target);
    if (it == index.end() || it->second == i) {
      throw std::invalid_argument("robot " + std::to_string(scenario.robots[i].id) +
                                  " tracks unknown robot " +
                                  std::to_string(scenario.robots[i].target));
    }
    target[i] = it->second;
    core::Impairment link = options.impairment;
    link.seed += static_cast<std::uint64_t>(scenario.robots[i].id);
    // The reference's speed bound is the trackers' own (--max-wheel-speed), as in a live
    // follower, so that lockstep equals offline.
    const core::DriveLimits drive{options.tracker.envelope.max_wheel_speed, scenario.limits.max_wheel_accel};
    followers.emplace_back(core::Follower(tracker, scenario.spacing, drive), link,
                           options.compensate, safety_config(scenario));
  }
  World world(std::move(bodies), options.dt);
  const core::LeaderProfile leader(scenario.profile, scenario.robots[0].start, duration,
                                   scenario.leader_start_accel);

  const auto steps = static_cast<std::uint64_t>(std::floor(duration / options.dt + 1e-9));
  // The lockstep world's rules (protocol/world_loop.hpp), with every answer in process:
  // the same step rule and the same command -> velocity path as over DDS.
  protocol::WorldLoopConfig rules;
  rules.robots = scenario.robots.size();
  rules.lockstep = true;
  rules.steps = steps;
  rules.dt = options.dt;
  protocol::WorldLoop loop(rules);
  std::vector<std::optional<core::Velocity>> applied(scenario.robots.size());
  Proximity proximity{std::numeric_limits<double>::infinity(), 0.0, -1, -1};
  bool states_out = false, done = false;
  const auto carry_out = [&](const std::vector<protocol::Action>& actions) {
    for (const protocol::Action& a : actions) {
      if (a.kind == protocol::Action::kPublishStates) {
        states_out = true;
      } else if (a.kind == protocol::Action::kRecord) {
        const auto states = world.states();
        for (std::size_t i = 0; i < states.size(); ++i) {
          sink(Row{world.time(), states[i].id, scenario.robots[i].target, states[i].pose, states[i].velocity,
                   loop.plan()[i].error});
        }
        done = done || a.k == steps;  // steps 0: state 0 only
      } else if (a.kind == protocol::Action::kStep) {
        for (std::size_t i = 0; i < applied.size(); ++i) applied[i] = loop.plan()[i].velocity;
        world.step(applied);
      } else if (a.kind == protocol::Action::kEnd) {
        done = true;
      }
    }
  };
  carry_out(loop.start(0));
  while (!done) {
    if (!states_out) throw std::logic_error("offline: the world's rules did not step");
    states_out = false;
    const auto states = world.states();
    const double t = world.time();
    const std::uint64_t k = loop.step();
    track_proximity(states, t, proximity);
    // Every robot answers state k from state k alone, as it does over DDS.
    for (std::size_t i = 0; i < states.size() && !done; ++i) {
      protocol::Command c;
      c.robot = i;
      c.writer = i + 1;
      c.seq = c.state_seq = k;
      core::Velocity v;
      if (i == 0) {
        v = leader.at(t);
      } else {
        const BodyState& ref = states[target[i]];
        core::DelayedFollower& f = followers[i - 1];
        f.receive_own({t, states[i].pose, states[i].velocity}, t, t);
        f.receive_target({t, ref.pose, ref.velocity}, t, t);
        const auto out = f.step(t);
        if (out) {
          v = out->command;
          c.error = out->error;
        } else {
          c.mode = protocol::Mode::kBrake;  // no usable command: brake
        }
      }
      c.u = v.u;
      c.r = v.r;
      carry_out(loop.on_command(c));
    }
  }
  return proximity;
}

void write_csv_row(std::FILE* out, const Row& row, std::string_view extra) {
  std::fprintf(out, "%.17g,%d,", row.t, row.robot);
  if (row.target >= 0) std::fprintf(out, "%d", row.target);
  std::fprintf(out, ",%.17g,%.17g,%.17g,%.17g,%.17g,", row.pose.x, row.pose.y, row.pose.psi,
               row.velocity.u, row.velocity.r);
  if (row.error) {
    std::fprintf(out, "%.17g,%.17g,%.17g", row.error->x_e, row.error->y_e, row.error->psi_e);
  } else {
    std::fputs(",,", out);
  }
  if (!extra.empty()) {
    std::fputc(',', out);
    std::fwrite(extra.data(), 1, extra.size(), out);
  }
  std::fputc('\n', out);
}

}  // namespace twr::sim
