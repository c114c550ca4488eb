#pragma once
// The end-of-run summary of a launch: tracking error after convergence and closest
// approach from the world's recording; samples, deadline misses and per-hop latency from
// the monitor's JSON report.

#include <string>

namespace twr::launch {

struct SummaryInputs {
  std::string recording;     ///< the world's --record CSV
  std::string monitor_json;  ///< twr-monitor --json; may be missing (then no latency)
  double converged_band_m = 0.05;  ///< "after convergence": from when |e| stays below this
  std::string discovery = {};       ///< how the processes discovered each other; empty: not said
  double launch_to_first_step_s = -1.0;  ///< wall time from launch to the world's first step; < 0: unknown
};

/// Builds the summary as JSON text (pretty) and a human-readable table. Throws
/// std::runtime_error naming a file that cannot be read. Without the monitor's JSON the
/// summary says so ("monitor_report" in the JSON, a line in the table); a recording whose
/// last row was cut (a world killed mid-write) is read up to its last complete row and
/// "cut_rows" counts what was left out.
struct Summary {
  std::string json;
  std::string table;
};
Summary summarize(const SummaryInputs& in);

}  // namespace twr::launch
