#pragma once
// PNG figures of recordings, drawn by gnuplot.

#include <string>
#include <vector>

namespace twr::sim {

/// One figure: the paths (x, y) of the reference and of each run's follower, or the three
/// errors against time, for a set of recordings in the offline CSV format.
struct FigureSpec {
  std::string png;  ///< output file name, inside the output directory
  std::string title;
  std::vector<std::string> runs;  ///< controller names; each has paper_<name>.csv
  bool paths = true;              ///< paths, or errors against time
};

/// Writes `dir`/figures.gp for `figures` and runs gnuplot on it, in `dir`, without a shell
/// (plot::run_gnuplot). Throws std::runtime_error when gnuplot is missing or fails (its
/// exit status in the message).
void draw_figures(const std::string& dir, const std::vector<FigureSpec>& figures);

}  // namespace twr::sim
