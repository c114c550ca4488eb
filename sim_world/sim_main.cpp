// twr-sim: the world. With --offline, runs a whole scenario in this one process.

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <memory>

#include "cli/controller_flags.hpp"
#include "sim_world/offline.hpp"

namespace {

int run_offline_command(const std::string& scenario_name, int followers,
                        const twr::cli::ControllerFlags& flags, double dt,
                        std::optional<double> duration, const std::string& csv_path) {
  if (scenario_name != "paper") {
    throw std::invalid_argument("--scenario: unknown scenario '" + scenario_name +
                                "' (valid: paper)");
  }
  const twr::sim::Scenario scenario = twr::sim::paper_scenario(followers);
  const twr::core::ControllerSpec spec = twr::cli::controller_spec(flags);
  twr::sim::OfflineOptions options;
  options.dt = dt;
  options.duration = duration;
  options.tracker = twr::cli::tracker_options(flags);

  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(nullptr, &std::fclose);
  std::FILE* out = stdout;
  if (csv_path != "-") {
    file.reset(std::fopen(csv_path.c_str(), "w"));
    if (!file) throw std::runtime_error("--csv: cannot open '" + csv_path + "' for writing");
    out = file.get();
  }
  std::fprintf(out, "%s\n", twr::sim::kCsvHeader);
  twr::sim::Row last_follower;
  twr::sim::run_offline(scenario, spec, options, [&](const twr::sim::Row& row) {
    twr::sim::write_csv_row(out, row);
    if (row.robot == followers) last_follower = row;
  });
  if (std::ferror(out) != 0) throw std::runtime_error("--csv: write to '" + csv_path + "' failed");
  if (last_follower.error) {
    std::fprintf(stderr,
                 "twr-sim: %s, %d follower(s), dt %g s, t_end %.4f s: last follower's error "
                 "x_e %.3g m, y_e %.3g m, psi_e %.3g rad\n",
                 spec.name.c_str(), followers, dt, last_follower.t, last_follower.error->x_e,
                 last_follower.error->y_e, last_follower.error->psi_e);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"twr-sim: the convoy's world (physics of every robot, eq. (1))"};
  bool offline = false;
  std::string scenario = "paper";
  int followers = 1;
  double dt = 0.001;
  std::optional<double> duration;
  std::string csv = "-";
  twr::cli::ControllerFlags controller;

  app.add_flag("--offline", offline,
               "run the scenario in this process (leader, followers and world), no DDS");
  app.add_option("--scenario", scenario, "scenario: paper (section IV of the paper)")
      ->capture_default_str();
  app.add_option("--followers", followers, "number of followers, each tracking the one ahead")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  app.add_option("--dt", dt, "world step [s]")->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--duration", duration, "simulated time [s] (default: the scenario's)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--csv", csv,
                 "recording: one row per robot per step, columns " +
                     std::string(twr::sim::kCsvHeader) + " ('-' = stdout)")
      ->capture_default_str();
  twr::cli::add_controller_flags(app, controller);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    if (!offline) {
      throw std::invalid_argument(
          "this build of twr-sim runs scenarios with --offline only (see --help)");
    }
    return run_offline_command(scenario, followers, controller, dt, duration, csv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "twr-sim: error: %s\n", e.what());
    return 1;
  }
}
