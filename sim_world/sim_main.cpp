// twr-sim: the world. With --offline, runs a whole scenario in this one process.

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <memory>

#include "cli/controller_flags.hpp"
#include "cli/convoy_flags.hpp"
#include "sim_world/offline.hpp"

namespace {

struct OfflineFlags {
  std::string scenario = "paper";
  int followers = 1;
  double dt = 0.001;
  std::optional<double> duration;
  std::string csv = "-";
  twr::cli::ControllerFlags controller;
  twr::cli::ProfileFlags profile;
  twr::cli::SpacingFlags spacing;
  bool spacing_given = false;
  std::optional<double> line_spacing;  // [m]
  double max_wheel_accel = std::numeric_limits<double>::infinity();
};

twr::sim::Scenario make_scenario(const OfflineFlags& f) {
  if (f.scenario == "paper") {
    twr::sim::Scenario s = twr::sim::paper_scenario(f.followers);
    if (f.spacing_given) s.spacing = twr::cli::spacing(f.spacing);
    if (f.profile.profile != "paper") s.profile = twr::cli::profile_shape(f.profile);
    return s;
  }
  const twr::core::Spacing sp = twr::cli::spacing(f.spacing);
  const double duration = f.duration.value_or(30.0);
  return twr::sim::line_scenario(f.followers, f.line_spacing.value_or(sp.d0 > 0 ? sp.d0 : 0.5),
                                 twr::cli::profile_shape(f.profile), duration, sp);
}

int run_offline_command(const OfflineFlags& f) {
  twr::sim::Scenario scenario = make_scenario(f);
  scenario.limits.max_wheel_speed = f.controller.max_wheel_speed;
  scenario.limits.track_width = f.controller.track_width;
  scenario.limits.max_wheel_accel = f.max_wheel_accel;
  const twr::core::ControllerSpec spec = twr::cli::controller_spec(f.controller);
  twr::sim::OfflineOptions options;
  options.dt = f.dt;
  options.duration = f.duration;
  options.tracker = twr::cli::tracker_options(f.controller);

  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(nullptr, &std::fclose);
  std::FILE* out = stdout;
  if (f.csv != "-") {
    file.reset(std::fopen(f.csv.c_str(), "w"));
    if (!file) throw std::runtime_error("--csv: cannot open '" + f.csv + "' for writing");
    out = file.get();
  }
  std::fprintf(out, "%s\n", twr::sim::kCsvHeader);
  twr::sim::Row last;
  const twr::sim::Proximity near =
      twr::sim::run_offline(scenario, spec, options, [&](const twr::sim::Row& row) {
        twr::sim::write_csv_row(out, row);
        if (row.robot == f.followers) last = row;
      });
  if (std::ferror(out) != 0) throw std::runtime_error("--csv: write to '" + f.csv + "' failed");
  std::fprintf(stderr, "twr-sim: %s, %s, %d follower(s), dt %g s, t_end %.4f s\n",
               scenario.name.c_str(), spec.name.c_str(), f.followers, f.dt, last.t);
  if (last.error) {
    std::fprintf(stderr, "twr-sim: last follower's error x_e %.3g m, y_e %.3g m, psi_e %.3g rad\n",
                 last.error->x_e, last.error->y_e, last.error->psi_e);
  }
  std::fprintf(stderr, "twr-sim: closest approach %.3f m (robots %d and %d at t = %.3f s)\n",
               near.min_distance, near.a, near.b, near.t);
  if (near.min_distance < 2.0 * scenario.robot_radius) {
    std::fprintf(stderr, "twr-sim: error: collision: robots %d and %d closer than %.3f m\n",
                 near.a, near.b, 2.0 * scenario.robot_radius);
    return 3;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"twr-sim: the convoy's world (physics of every robot, eq. (1))"};
  bool offline = false;
  OfflineFlags f;
  app.add_flag("--offline", offline,
               "run the scenario in this process (leader, followers and world), no DDS");
  app.add_option("--scenario", f.scenario,
                 "paper: section IV of the paper (no spacing unless given); line: a chain "
                 "at rest in a line behind the leader")
      ->check(CLI::IsMember({"paper", "line"}))
      ->capture_default_str();
  app.add_option("--followers", f.followers, "number of followers, each tracking the one ahead")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  app.add_option("--line-spacing", f.line_spacing,
                 "line scenario: distance between robots at the start [m] (default: d0)")
      ->check(CLI::PositiveNumber);
  app.add_option("--dt", f.dt, "world step [s]")->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--duration", f.duration,
                 "simulated time [s] (default: the scenario's; line: 30)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--max-wheel-accel", f.max_wheel_accel,
                 "world: wheel acceleration limit [m/s^2] (default: none)")
      ->check(CLI::PositiveNumber);
  app.add_option("--csv", f.csv,
                 "recording: one row per robot per step, columns " +
                     std::string(twr::sim::kCsvHeader) + " ('-' = stdout)")
      ->capture_default_str();
  twr::cli::add_controller_flags(app, f.controller);
  twr::cli::add_profile_flags(app, f.profile);
  twr::cli::add_spacing_flags(app, f.spacing);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  f.spacing_given = app.count("--gap-s") + app.count("--d0") + app.count("--gap-m") > 0;
  try {
    if (!offline) {
      throw std::invalid_argument(
          "this build of twr-sim runs scenarios with --offline only (see --help)");
    }
    return run_offline_command(f);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "twr-sim: error: %s\n", e.what());
    return 1;
  }
}
