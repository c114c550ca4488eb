#include <cmath>
#include <cstdio>

#include "core/profile.hpp"
#include "design/commands.hpp"
#include "design/maps.hpp"
#include "design/progress.hpp"
#include "design/report.hpp"

namespace twr::design {

CLI::App* add_roa_command(CLI::App& app, RoaFlags& f) {
  CLI::App* cmd = app.add_subcommand(
      "roa",
      "Region of attraction: simulate every cell of a grid of initial errors (x_e, y_e, psi_e) "
      "against a reference motion and report the fraction that converges into the band by T");
  f.controller.max_wheel_speed = kDefaultWheelSpeed;
  cli::add_controller_flags(*cmd, f.controller);
  cmd->get_option("--max-wheel-speed")
      ->description(
          "wheel speed limit of the (u, r) envelope [m/s]: commands outside it are "
          "flagged, and clipped with --saturate on")
      ->capture_default_str();
  cmd->add_option("--compare", f.compare,
                  "further Table I/II controllers to sweep and draw beside --controller, "
                  "comma-separated (e.g. 3c)")
      ->delimiter(',')
      ->group("Controller");
  f.sweep.references = {"straight", "turn", "paper"};
  add_sweep_flags(*cmd, f.sweep);
  cmd->add_option("--png", f.png_dir,
                  "draw the maps (gnuplot) into this directory: roa_<reference>_xy.png and "
                  "roa_psi_y.png, with their data and plots.gp")
      ->group("Output");
  cmd->add_option("--slices", f.slices_deg,
                  "psi_e [deg] of the x_e-y_e maps, comma-separated (the nearest layers are drawn)")
      ->delimiter(',')
      ->capture_default_str()
      ->group("Output");
  return cmd;
}

int run_roa(const RoaFlags& f) {
  const Grid grid = sweep_grid(f.sweep);
  const core::TrackerOptions options = cli::tracker_options(f.controller);
  const SimOptions sim = sweep_sim(f.sweep, options.envelope);
  std::vector<core::ControllerSpec> specs{cli::controller_spec(f.controller)};
  for (const std::string& name : f.compare) specs.push_back(core::paper_controller(name));
  const bool show = f.sweep.progress || is_terminal(stderr);
  for (const std::string& ref : f.sweep.references) {
    if (ref == "paper" && sim.horizon > core::kPaperDuration) {
      std::fprintf(stderr,
                   "twr-design roa: note: the paper's S stops at 2 pi s; after it y_e cannot be "
                   "corrected (eq. (11) at u_b = 0), so --horizon %g judges a stopped reference\n",
                   sim.horizon);
    }
  }

  std::vector<RoaRun> runs;
  for (const std::string& ref_name : f.sweep.references) {
    for (const core::ControllerSpec& spec : specs) {
      RoaRun run{spec.name, parse_reference(ref_name), {}};
      ProgressMeter meter("roa " + spec.name + " on " + ref_name, "cells", show);
      run.result =
          sweep_roa({spec, options, run.reference, grid, sim}, f.sweep.jobs,
                    [&](std::size_t done, std::size_t total) { meter.update(done, total); });
      meter.finish();
      if (!f.sweep.json) std::printf("%s\n", roa_run_text(run, sim).c_str());
      std::fflush(stdout);
      runs.push_back(std::move(run));
    }
  }
  if (f.sweep.json) {
    nlohmann::json out = settings_json(grid, sim);
    out["runs"] = nlohmann::json::array();
    for (const RoaRun& r : runs) out["runs"].push_back(roa_run_json(r));
    std::printf("%s\n", out.dump(2).c_str());
  }
  if (f.png_dir) {
    std::vector<double> slices;
    for (double d : f.slices_deg) slices.push_back(d * core::kPi / 180.0);
    const auto pngs = draw_roa_maps(*f.png_dir, runs, slices);
    for (const auto& png : pngs)
      std::fprintf(stderr, "twr-design roa: wrote %s/%s\n", f.png_dir->c_str(), png.c_str());
  }
  return 0;
}

}  // namespace twr::design
