#pragma once
// PNG figures of twr-design, drawn by gnuplot: region-of-attraction maps and the step
// response of a LAS design. Data and the script (plots.gp) stay in the output directory.

#include <string>
#include <vector>

#include "design/gains.hpp"
#include "design/roa.hpp"

namespace twr::design {

/// One controller on one reference.
struct RoaRun {
  std::string controller;  ///< its name, as shown in the figures
  ReferenceKind reference = ReferenceKind::kStraight;
  RoaResult result;
};

/// The class a cell is drawn with: 0 converged, 1 converged with its command outside the
/// envelope, 2 not converged, 3 not converged and outside the envelope, 4 no command.
int cell_class(const RunResult& r);

/// Writes `dir`/data/*.dat and `dir`/plots.gp and runs gnuplot (plot::run_gnuplot) on it:
/// roa_<reference>_xy.png for each reference (x_e-y_e maps at the psi_e layers nearest to
/// `slices` [rad]; a row per controller) and roa_psi_y.png (psi_e-y_e at the x_e column
/// nearest 0; a row per reference, a column per controller). Returns the PNG names.
/// Throws std::runtime_error when a file cannot be written or gnuplot fails.
std::vector<std::string> draw_roa_maps(const std::string& dir, const std::vector<RoaRun>& runs,
                                       const std::vector<double>& slices,
                                       const std::string& gnuplot = "gnuplot");

/// Writes `dir`/step.dat and `dir`/plots.gp drawing step_response.png, and runs gnuplot.
std::string draw_step_response(const std::string& dir, const GainsReport& report,
                               const StepResponse& response,
                               const std::string& gnuplot = "gnuplot");

}  // namespace twr::design
