#include <cmath>
#include <sstream>

#include "design/commands.hpp"

namespace twr::design {

const CLI::Validator& positive() {
  static const CLI::Validator check(
      [](std::string& text) -> std::string {
        double v = 0.0;
        std::istringstream in(text);
        if (in >> v && in.eof() && v > 0.0 && std::isfinite(v)) return {};
        return "must be a finite number > 0 (got " + text + ")";
      },
      "> 0", "positive");
  return check;
}

void add_sweep_flags(CLI::App& app, SweepFlags& f, bool progress_flag) {
  const std::string group = "Sweep";
  app.add_option("--reference", f.references,
                 "reference motions, comma-separated: straight (1 m/s), turn (1 m/s, 0.5 rad/s), "
                 "paper (the S of eq. (32), stopped after 2 pi s)")
      ->delimiter(',')
      ->check(CLI::IsMember({"straight", "turn", "paper"}))
      ->capture_default_str()
      ->group(group);
  app.add_option("--radius", f.radius, "R: x_e and y_e span [-R, R] [m]")
      ->check(positive())
      ->capture_default_str()
      ->group(group);
  app.add_option("--n-xy", f.n_xy,
                 "cells along x_e and along y_e (cell centres; odd puts one on 0)")
      ->check(CLI::Range(1, 1001))
      ->capture_default_str()
      ->group(group);
  app.add_option("--n-psi", f.n_psi, "cells along psi_e in [-pi, pi] (cell centres)")
      ->check(CLI::Range(1, 1001))
      ->capture_default_str()
      ->group(group);
  app.add_option("--dt", f.dt, "integration step (exact arcs, eq. (1)) [s]")
      ->check(positive())
      ->capture_default_str()
      ->group(group);
  app.add_option("--horizon", f.horizon, "T: each run lasts [0, T] [s]")
      ->check(positive())
      ->capture_default_str()
      ->group(group);
  app.add_option("--band", f.band,
                 "converged: |x_e|, |y_e| < band [m] and |psi_e| < band [rad] from some t <= T "
                 "through T")
      ->check(positive())
      ->capture_default_str()
      ->group(group);
  app.add_option("--saturate", f.saturate,
                 "on: clip commands into the wheel envelope; off: only flag the cells whose "
                 "command left it")
      ->check(CLI::IsMember({"on", "off"}))
      ->capture_default_str()
      ->group(group);
  app.add_option("--jobs", f.jobs, "worker threads (default: the cores of this machine)")
      ->check(CLI::Range(1, 1024))
      ->capture_default_str()
      ->group(group);
  app.add_flag("--json", f.json, "print the results as JSON on stdout instead of text")
      ->group(group);
  if (progress_flag) {
    app.add_flag("--progress", f.progress, "show progress on stderr even when it is not a terminal")
        ->group(group);
  }
}

Grid sweep_grid(const SweepFlags& f) {
  Grid g{f.radius, f.n_xy, f.n_psi};
  g.validate();
  return g;
}

SimOptions sweep_sim(const SweepFlags& f, const core::Envelope& envelope) {
  if (f.horizon < f.dt) {
    std::ostringstream msg;
    msg << "--horizon " << f.horizon << " is shorter than --dt " << f.dt;
    throw std::invalid_argument(msg.str());
  }
  return {f.dt, f.horizon, f.band, f.saturate == "on", envelope};
}

}  // namespace twr::design
