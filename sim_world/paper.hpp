#pragma once
// Section IV of the paper as one call per controller: run, record, measure.

#include <optional>
#include <string>
#include <vector>

#include "core/metrics.hpp"
#include "sim_world/offline.hpp"

namespace twr::sim {

/// Convergence times the paper reports for x_e, y_e, psi_e [s] (read off its Figures 3
/// and 5; Table II's controllers have none).
struct PaperFigures {
  double x_e, y_e, psi_e;
};
std::optional<PaperFigures> paper_reported_settling(const std::string& controller);

/// One controller on the paper scenario.
struct PaperRun {
  std::string controller;
  std::vector<Row> rows;  ///< the full recording, both robots
  core::ErrorMetrics x_e, y_e, psi_e;
};

/// Runs `controller` (a Table I/II name) on paper_scenario(1) at step dt [s] and measures
/// robot A's errors with settling band `band` (|e| < band from then on) [m or rad].
PaperRun run_paper(const std::string& controller, double dt, double band);

}  // namespace twr::sim
