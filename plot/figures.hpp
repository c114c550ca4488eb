#pragma once
// The figures of twr-plot: data files and one gnuplot script in the output directory, then
// gnuplot run on it. The script stays there to be edited and rerun by hand.

#include <string>
#include <vector>

#include "plot/latency.hpp"
#include "plot/recording.hpp"

namespace twr::plot {

/// What to draw. Either input may be absent (nullptr), not both.
struct PlotRequest {
  const Recording* recording = nullptr;
  const LatencySamples* latency = nullptr;
  std::string latency_path;  ///< shown in the latency figure's title
  std::string out_dir;       ///< created when missing
};

/// The script's name inside the output directory.
inline constexpr const char* kScriptName = "plots.gp";

/// Writes `out_dir`/data/robot_<id>.dat (columns t x y psi x_e y_e psi_e dist, with
/// dist = hypot(x_e, y_e) [m] and NaN where a row has no error), data/latency_*.dat (one
/// latency [us] a line) and `out_dir`/plots.gp, which draws paths.png, errors.png and
/// distance.png from a recording (the last two only when it has a follower) and
/// latency.png from latencies. Returns the PNG names the script draws. Throws
/// std::runtime_error when a file cannot be written.
std::vector<std::string> write_plots(const PlotRequest& request);

/// Runs `gnuplot` (a program name looked up in PATH, or a path) on `script` (a file name
/// inside `out_dir`; plots.gp by default) with `out_dir` as working directory, without a
/// shell (fork and exec: any character in `out_dir` is safe). Throws std::runtime_error
/// when it is not found (naming scripts/install-deps) or exits non-zero (with its status).
void run_gnuplot(const std::string& out_dir, const std::string& gnuplot = "gnuplot",
                 const std::string& script = kScriptName);

}  // namespace twr::plot
