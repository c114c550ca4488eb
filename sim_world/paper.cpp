#include "sim_world/paper.hpp"

#include <map>

namespace twr::sim {

std::optional<PaperFigures> paper_reported_settling(const std::string& controller) {
  static const std::map<std::string, PaperFigures> kReported{
      {"1a", {4.0, 2.8, 3.6}}, {"1b", {1.3, 1.0, 1.8}}, {"1c", {1.8, 0.9, 1.8}},
      {"2a", {4.0, 2.8, 2.8}}, {"2b", {0.7, 0.6, 1.0}}, {"2c", {0.8, 0.6, 0.9}},
  };
  const auto it = kReported.find(controller);
  if (it == kReported.end()) return std::nullopt;
  return it->second;
}

PaperRun run_paper(const std::string& controller, double dt, double band) {
  PaperRun run;
  run.controller = controller;
  OfflineOptions options;
  options.dt = dt;
  std::vector<double> t, x, y, psi;
  run_offline(paper_scenario(1), core::paper_controller(controller), options,
              [&](const Row& row) {
                run.rows.push_back(row);
                if (row.error) {
                  t.push_back(row.t);
                  x.push_back(row.error->x_e);
                  y.push_back(row.error->y_e);
                  psi.push_back(row.error->psi_e);
                }
              });
  run.x_e = core::error_metrics(t, x, band);
  run.y_e = core::error_metrics(t, y, band);
  run.psi_e = core::error_metrics(t, psi, band);
  return run;
}

}  // namespace twr::sim
