#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "design/commands.hpp"
#include "design/report.hpp"
#include "design/tune.hpp"

namespace twr::design {
namespace {

void add_range(CLI::App& cmd, const char* name, std::vector<double>& range, const char* what) {
  cmd.add_option(name, range, what)
      ->delimiter(',')
      ->expected(2)
      ->check(positive())
      ->capture_default_str()
      ->group("Search");
}

void check_range(const char* flag, const std::vector<double>& r) {
  if (r.size() == 2 && r[0] <= r[1]) return;
  std::ostringstream msg;
  msg << flag << " must be MIN,MAX with MIN <= MAX (got";
  for (double v : r) msg << ' ' << v;
  msg << ")";
  throw std::invalid_argument(msg.str());
}

}  // namespace

CLI::App* add_tune_command(CLI::App& app, TuneFlags& f) {
  CLI::App* cmd = app.add_subcommand(
      "tune",
      "Search (tau, zeta, omega_n) for the LAS design with the least IAE (x_e + y_e + psi_e) on "
      "the paper scenario whose region of attraction stays at or above --min-roa; compares it "
      "with 2c and 3c");
  add_range(*cmd, "--tau-range", f.tau_range, "search range of tau [s]: MIN,MAX");
  add_range(*cmd, "--zeta-range", f.zeta_range, "search range of zeta [-]: MIN,MAX");
  add_range(*cmd, "--omega-range", f.omega_range, "search range of omega_n [rad/s]: MIN,MAX");
  cmd->add_option("--u-b", f.u_b, "design speed of every candidate [m/s]")
      ->check(positive())
      ->capture_default_str()
      ->group("Search");
  cmd->add_option("--min-roa", f.min_roa, "least converged fraction of the ROA grid, in [0, 1]")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str()
      ->group("Search");
  cmd->add_option("--coarse", f.coarse, "log-spaced points per axis of the first grid")
      ->check(CLI::Range(2, 20))
      ->capture_default_str()
      ->group("Search");
  cmd->add_option("--max-evaluations", f.max_evaluations,
                  "designs simulated on the scenario at most (coarse grid included)")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str()
      ->group("Search");
  cmd->add_option("--max-wheel-speed", f.max_wheel_speed,
                  "wheel speed limit of the (u, r) envelope [m/s] (actuator limit)")
      ->check(positive())
      ->capture_default_str()
      ->group("Search");
  cmd->add_option("--track-width", f.track_width, "wheel track of the envelope [m]")
      ->check(positive())
      ->capture_default_str()
      ->group("Search");
  // The ROA check: a coarse grid on the paper's S, with the actuator limits applied.
  f.sweep.references = {"paper"};
  f.sweep.n_xy = 9;
  f.sweep.n_psi = 9;
  f.sweep.saturate = "on";
  add_sweep_flags(*cmd, f.sweep, /*progress_flag=*/false);  // tune logs a line a step
  cmd->get_option("--reference")
      ->description("reference of the ROA check: straight, turn or paper")
      ->expected(1);
  return cmd;
}

int run_tune(const TuneFlags& f) {
  check_range("--tau-range", f.tau_range);
  check_range("--zeta-range", f.zeta_range);
  check_range("--omega-range", f.omega_range);
  TuneOptions o;
  o.bounds = {f.tau_range[0],  f.tau_range[1],   f.zeta_range[0],
              f.zeta_range[1], f.omega_range[0], f.omega_range[1]};
  o.u_design = f.u_b;
  o.coarse = f.coarse;
  o.max_evaluations = f.max_evaluations;
  o.min_roa = f.min_roa;
  o.jobs = f.sweep.jobs;
  o.roa.reference = parse_reference(f.sweep.references.at(0));
  o.roa.grid = sweep_grid(f.sweep);
  o.roa.sim = sweep_sim(f.sweep, {f.max_wheel_speed, f.track_width});
  const TuneResult r = tune(o, [](const std::string& line) {
    std::fprintf(stderr, "twr-design tune: %s\n", line.c_str());
  });
  if (f.sweep.json) {
    std::printf("%s\n", tune_json(r, o).dump(2).c_str());
  } else {
    std::printf("%s", tune_text(r, o).c_str());
  }
  return r.best ? 0 : 1;
}

}  // namespace twr::design
