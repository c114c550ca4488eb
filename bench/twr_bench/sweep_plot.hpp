// sweep_plot.hpp: the sweep's points, curves and stability limits, and its PNGs.
#pragma once

#include <string>
#include <vector>

#include "bench/twr_bench/sweep.hpp"
#include "plot/convoy_score.hpp"

namespace twr::bench {

// One convoy run of the sweep.
struct SweepPoint {
  int index = 0;
  std::string axis;  // delay | loss | string
  std::string controller;
  bool compensate = false;
  double delay_ms = 0, loss_pct = 0;
  bool realtime = false;
  std::string policy = "headway";  // the followers' --spacing-policy
  // Outcome
  std::string error;  // the run failed (not: the convoy was unstable)
  bool collision = false;
  double closest_m = 0;  // closest approach of two robots [m] (NaN: not reported)
  bool stable = false;
  plot::ConvoyScore score;
  double wall_s = 0;
};

// A curve: one controller, with or without compensation.
struct Curve {
  std::string controller;
  bool compensate = false;
  std::string name() const { return controller + (compensate ? " +comp" : ""); }
};

// The lockstep (or real-time) point of `curve` at `value` on `axis`; nullptr if none.
const SweepPoint* find_point(const std::vector<SweepPoint>& points, const std::string& axis, const Curve& curve,
                             double value, bool realtime);

// Walking up the grid: the last value before the first unstable point (NaN: none stable),
// and that first unstable value (NaN: every point stable).
struct StabilityLimit {
  double stable_up_to;
  double first_unstable;
};
StabilityLimit stability_limit(const std::vector<SweepPoint>& points, const std::string& axis, const Curve& curve,
                               const std::vector<double>& values);

// Writes data files and plots.gp into `dir`, runs gnuplot; returns the PNG names:
// sweep_delay.png, sweep_loss.png and (with string runs) string_stability.png.
std::vector<std::string> write_sweep_plots(const std::string& dir, const std::vector<SweepPoint>& points,
                                           const std::vector<Curve>& curves, const SweepOptions& o);

}  // namespace twr::bench
