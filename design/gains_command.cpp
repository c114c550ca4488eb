#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "design/commands.hpp"
#include "design/gains.hpp"
#include "design/maps.hpp"
#include "design/report.hpp"

namespace twr::design {

CLI::App* add_gains_command(CLI::App& app, GainsFlags& f) {
  CLI::App* cmd = app.add_subcommand(
      "gains",
      "LAS gains by pole domination, eq. (25): K, the closed-loop poles of G - HK, which part "
      "dominates, and the stability criteria (30)");
  cmd->add_option("--tau", f.tau, "time constant of the first-order part [s]")
      ->capture_default_str();
  cmd->add_option("--zeta", f.zeta, "damping of the second-order part [-]")->capture_default_str();
  cmd->add_option("--omega-n", f.omega_n, "natural frequency of the second-order part [rad/s]")
      ->capture_default_str();
  cmd->add_option("--u-b", f.u_b, "reference speed the gains are designed at [m/s]")
      ->capture_default_str();
  cmd->add_option("--plot", f.plot_dir,
                  "draw the step response of the linearised closed loop into this directory "
                  "(step_response.png, step.dat, plots.gp; gnuplot)");
  cmd->add_option("--t-end", f.t_end,
                  "length of the step response [s] (0: six times the slowest time constant)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_flag("--json", f.json, "print the design as JSON on stdout instead of text");
  return cmd;
}

int run_gains(const GainsFlags& f) {
  GainsReport report;
  try {
    report = gains_report({f.tau, f.zeta, f.omega_n, f.u_b});
  } catch (const std::invalid_argument& e) {
    std::ostringstream msg;
    msg << "--tau " << f.tau << " --zeta " << f.zeta << " --omega-n " << f.omega_n << " --u-b "
        << f.u_b << ": " << e.what();
    throw std::invalid_argument(msg.str());
  }
  const double slowest = std::max(report.first_order.real(), report.second_order.real());
  const double t_end = f.t_end > 0.0 ? f.t_end : 6.0 / std::abs(slowest);
  const StepResponse step = step_response(report, t_end, t_end / 1000.0);
  if (f.json) {
    nlohmann::json out = gains_json(report);
    out["step"] = {{"settle_x_2pct", step.settle_x},
                   {"settle_y_2pct", step.settle_y},
                   {"overshoot_y", step.overshoot_y}};
    std::printf("%s\n", out.dump(2).c_str());
  } else {
    std::printf("%s", gains_text(report).c_str());
    std::printf(
        "linearised step response: x step settles (2 %%) in %.3f s; y step settles in "
        "%.3f s with %.1f %% overshoot\n",
        step.settle_x, step.settle_y, 100.0 * step.overshoot_y);
  }
  if (f.plot_dir) {
    const std::string png = draw_step_response(*f.plot_dir, report, step);
    std::fprintf(stderr, "twr-design gains: wrote %s/%s\n", f.plot_dir->c_str(), png.c_str());
  }
  return 0;
}

}  // namespace twr::design
