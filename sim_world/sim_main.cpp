// twr-sim: the world. By default the live world over DDS in real time; --lockstep steps
// in lockstep with the robot processes; --offline runs the same scenario with leader and
// followers in this process.

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <exception>
#include <memory>

#include "cli/controller_flags.hpp"
#include "cli/convoy_flags.hpp"
#include "cli/dds_flags.hpp"
#include "cli/exit_codes.hpp"
#include "cli/shutdown.hpp"
#include "cli/text.hpp"
#include "cli/version.hpp"
#include "comm/transport.hpp"
#include "comm/version.hpp"
#include "sim_world/live_world.hpp"
#include "sim_world/offline.hpp"
#include "sim_world/sim_flags.hpp"
#include "sim_world/world_file.hpp"

namespace {

using Flags = twr::sim::SimFlags;

// The world's defaults outside the paper scenario (the paper states no limits).
using twr::core::kDefaultWheelAccel;
using twr::core::kDefaultWheelSpeed;

twr::sim::Scenario make_scenario(const Flags& f) {
  twr::sim::Scenario s;
  if (f.scenario == "paper" && f.robots_file.empty()) {
    s = twr::sim::paper_scenario(f.followers);
    if (f.spacing_given) s.spacing = twr::cli::spacing(f.spacing);
    if (f.profile.profile != "paper") s.profile = twr::cli::profile_shape(f.profile);
  } else {
    const twr::core::Spacing sp = twr::cli::spacing(f.spacing);
    s = twr::sim::line_scenario(f.followers, f.line_spacing.value_or(sp.d0 > 0 ? sp.d0 : 0.5),
                                twr::cli::profile_shape(f.profile), 30.0, sp);
    s.limits.max_wheel_speed = kDefaultWheelSpeed;
    s.limits.max_wheel_accel = kDefaultWheelAccel;
    if (!f.robots_file.empty()) {
      s = twr::sim::read_world_file(f.robots_file, s);
      s.name = "file " + f.robots_file;
    }
  }
  if (f.wheel_speed_given) s.limits.max_wheel_speed = f.controller.max_wheel_speed;
  if (f.max_wheel_accel) s.limits.max_wheel_accel = *f.max_wheel_accel;
  s.limits.track_width = f.controller.track_width;
  if (f.robot_radius) s.robot_radius = *f.robot_radius;
  s.safety = !f.safety.off;
  s.safety_min_gap = f.safety.min_gap;
  if (f.duration) s.duration = *f.duration;
  s.leader_start_accel = twr::cli::start_accel(f.profile);
  s.limits.validate();
  return s;
}

int report_proximity(const twr::sim::Proximity& near, double radius) {
  if (near.a < 0) return 0;  // fewer than two robots, or no step was run
  std::fprintf(stderr, "twr-sim: closest approach %.3f m (robots %d and %d at t = %.3f s)\n",
               near.min_distance, near.a, near.b, near.t);
  if (near.min_distance < 2.0 * radius) {
    std::fprintf(stderr, "twr-sim: error: collision: robots %d and %d closer than %.3f m\n",
                 near.a, near.b, 2.0 * radius);
    return 3;
  }
  return 0;
}

int run_offline_command(const Flags& f, const twr::sim::Scenario& scenario) {
  const twr::core::ControllerSpec spec = twr::cli::controller_spec(f.controller);
  twr::sim::OfflineOptions options;
  options.dt = f.dt;
  options.tracker = twr::cli::tracker_options(f.controller);
  options.impairment = twr::cli::impairment(f.impairment);
  options.compensate = f.impairment.compensate;
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(nullptr, &std::fclose);
  std::FILE* out = stdout;
  if (f.csv != "-") {
    file.reset(std::fopen(f.csv.c_str(), "w"));
    if (!file) throw std::runtime_error("--csv: cannot open '" + f.csv + "' for writing");
    out = file.get();
  }
  std::fprintf(out, "%s\n", twr::sim::kCsvHeader);
  twr::sim::Row last;
  const int last_id = scenario.robots.back().id;
  const twr::sim::Proximity near =
      twr::sim::run_offline(scenario, spec, options, [&](const twr::sim::Row& row) {
        twr::sim::write_csv_row(out, row);
        if (row.robot == last_id) last = row;
      });
  if (std::ferror(out) != 0) throw std::runtime_error("--csv: write to '" + f.csv + "' failed");
  std::fprintf(stderr, "twr-sim: %s, %s, %zu robots, dt %g s, t_end %.4f s\n",
               scenario.name.c_str(), spec.name.c_str(), scenario.robots.size(), f.dt, last.t);
  if (last.error) {
    std::fprintf(stderr, "twr-sim: last robot's error x_e %.3g m, y_e %.3g m, psi_e %.3g rad\n",
                 last.error->x_e, last.error->y_e, last.error->psi_e);
  }
  return report_proximity(near, scenario.robot_radius);
}

int run_live_command(const Flags& f, const twr::sim::Scenario& scenario) {
  twr::cli::install_shutdown_handlers();
  const bool realtime = !f.lockstep;
  if (realtime && f.dt_given) {
    throw std::invalid_argument("--dt is for --lockstep and --offline; real time steps at --rate");
  }
  if (!realtime && f.remove_after > 0.0) {
    throw std::invalid_argument("--remove-after is for real time (got " + twr::cli::number_text(f.remove_after) +
                                " with --lockstep, where a silent robot aborts the run)");
  }
  if (f.state_batch && !f.dds.secure.empty()) {
    throw std::invalid_argument(
        "--state-batch with --secure '" + f.dds.secure +
        "': the security permissions grant states per robot topic "
        "(twr/<id>/state); the batch would show every robot's state to every reader");
  }
  const double dt = realtime ? 1.0 / f.rate : f.dt;
  twr::sim::LiveConfig c;
  c.domain = f.dds.domain;
  c.transport = twr::cli::transport(f.dds, "world");
  twr::cli::apply_rt_flags(f.dds.rt);
  c.robots = scenario.robots;
  c.limits = scenario.limits;
  c.robot_radius = scenario.robot_radius;
  c.dt = dt;
  // Steps to run: 0 means forever, so a duration must make at least one (and a count).
  const double steps = std::floor(scenario.duration / dt + 1e-9);
  if (!f.forever && !(steps >= 1.0 && steps <= 1e12)) {
    throw twr::cli::BadFlag("--duration " + twr::cli::number_text(scenario.duration) + " s makes " +
                            twr::cli::number_text(steps) + " steps of " + twr::cli::number_text(dt) +
                            " s: give 1 to 1e12 steps, or --forever");
  }
  c.steps = f.forever ? 0 : static_cast<std::uint64_t>(steps);
  c.record_path = f.record;
  c.start_timeout_s = f.start_timeout;
  c.silence_timeout_s = f.silence_timeout;
  c.rate_hz = f.rate;
  c.monitors = f.monitors;
  c.cmd_timeout_s = f.cmd_timeout;
  c.remove_after_s = f.remove_after;
  c.noise_pos_m = f.noise_pos;
  c.noise_psi_rad = f.noise_psi;
  c.seed = f.seed;
  c.state_batch = f.state_batch;
  c.stop_requested = [] { return twr::cli::shutdown_requested(); };  // SIGINT/SIGTERM
  std::fprintf(stderr, "twr-sim: %s, %zu robots, %s, dt %g s, %s, domain %d\n",
               scenario.name.c_str(), scenario.robots.size(),
               realtime ? ("real time at " + std::to_string(static_cast<int>(f.rate)) + " Hz").c_str()
                        : "lockstep",
               dt, f.forever ? "until stopped" : (std::to_string(c.steps) + " steps").c_str(),
               f.dds.domain);
  const twr::sim::LiveSummary s =
      realtime ? twr::sim::run_realtime_world(c) : twr::sim::run_lockstep_world(c);
  std::fprintf(stderr, "twr-sim: %llu steps in %.3f s: %.0f steps/s",
               static_cast<unsigned long long>(s.steps), s.wall_s,
               s.wall_s > 0 ? static_cast<double>(s.steps) / s.wall_s : 0.0);
  if (realtime) {
    std::fprintf(stderr, ", %llu late steps (", static_cast<unsigned long long>(s.late_steps));
    for (std::size_t i = 0; i < s.late_per_robot.size(); ++i) {
      std::fprintf(stderr, "%s%d: %llu", i ? ", " : "", c.robots[i].id,
                   static_cast<unsigned long long>(s.late_per_robot[i]));
    }
    std::fprintf(stderr, "), %llu overruns (worst %.0f us late), %llu braked robot-steps\n",
                 static_cast<unsigned long long>(s.overruns), s.max_lateness_us,
                 static_cast<unsigned long long>(s.braking_steps));
  } else {
    std::fprintf(stderr, ", %llu re-sends\n", static_cast<unsigned long long>(s.resends));
  }
  std::fprintf(stderr, "twr-sim: loop latency (state published -> command received) p50 %.0f us, "
               "p99 %.0f us, max %.0f us\n", s.loop.p50, s.loop.p99, s.loop.max);
  std::fprintf(stderr, "twr-sim: loop p90 %.0f us, p99.9 %.0f us, N %llu; command hop (robot "
               "write -> world has it) p50 %.0f, p90 %.0f, p99 %.0f, p99.9 %.0f, max %.0f us, "
               "N %llu\n", s.loop.p90, s.loop.p999, static_cast<unsigned long long>(s.loop.n),
               s.cmd_hop.p50, s.cmd_hop.p90, s.cmd_hop.p99, s.cmd_hop.p999, s.cmd_hop.max,
               static_cast<unsigned long long>(s.cmd_hop.n));
  std::fprintf(stderr,
               "twr-sim: step loop (the step's first state write -> command received) "
               "p50 %.0f us, p99 %.0f us, N %llu\n",
               s.step_loop.p50, s.step_loop.p99, static_cast<unsigned long long>(s.step_loop.n));
  if (s.max_cmd_writers > 1) {
    std::fprintf(stderr, "twr-sim: up to %zu writers at once on one robot's command topic\n", s.max_cmd_writers);
  }
  if (s.cmd_drops > 0) {
    std::fprintf(stderr, "twr-sim: %llu commands dropped by the sample checks and the world's rules (never applied)\n",
                 static_cast<unsigned long long>(s.cmd_drops));
  }
  const int prox = report_proximity(s.proximity, c.robot_radius);
  if (!s.record_error.empty()) {  // the run went on; its recording did not
    std::fprintf(stderr, "twr-sim: error: %s\n", s.record_error.c_str());
    return 1;
  }
  if (s.interrupted) return 128 + twr::cli::shutdown_signal();
  return prox;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"twr-sim: the convoy's world (physics of every robot, eq. (1))"};
  twr::cli::add_version_flag(app, "twr-sim", twr::comm::fastdds_version());
  Flags f;
  twr::sim::add_sim_flags(app, f);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return twr::cli::parse_exit(app, e);
  }
  try {
    const twr::sim::Scenario scenario = make_scenario(f);
    return f.offline ? run_offline_command(f, scenario) : run_live_command(f, scenario);
  } catch (const twr::cli::BadFlag& e) {
    std::fprintf(stderr, "twr-sim: error: %s\n", e.what());
    return twr::cli::kExitConfig;
  } catch (const std::exception& e) {
    return twr::cli::error_exit("twr-sim", e);
  }
}
