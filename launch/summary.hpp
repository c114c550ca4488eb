#pragma once
// The end-of-run summary of a launch: each follower's tracking error to its TRUE reference
// (rebuilt from the world's recording of its target, plot/convoy_score.hpp: not the error
// its own commands carried, which a frozen or hijacked follower does not report), closest
// approach, the braked, held and late intervals of the real-time recording, and samples,
// deadline misses and per-hop latency from the monitor's JSON report.

#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "core/spacing.hpp"

namespace twr::launch {

struct SummaryInputs {
  std::string recording;           ///< the world's --record CSV
  std::string monitor_json;        ///< twr-monitor --json; may be missing (then no latency)
  double converged_band_m = 0.05;  ///< "converged": |e| below this ...
  double converged_hold_s = 1.0;   ///< ... for this long (or to the end of the run)
  /// Each follower's spacing (its gap_s and d0), for its true reference; empty: core's default.
  std::function<core::Spacing(int)> spacing_of = {};
  std::string discovery = {};            ///< how the processes discovered each other; empty: not said
  std::string states = {};  ///< how the states travelled (batched or per robot); empty: not said
  double launch_to_first_step_s = -1.0;  ///< wall time from launch to the world's first step; < 0: unknown
  /// What the run lost: each file or log that could not be written whole, each child that
  /// failed with its last line (a world that could not write its recording names the
  /// file, the errno and the rows it holds). In the JSON ("lost") and the table.
  std::vector<std::string> lost = {};
};

inline constexpr double kNotMeasured = std::numeric_limits<double>::quiet_NaN();

/// [from_s, to_s] in sim time: consecutive rows of one robot with a flag set.
struct Interval {
  double from_s = 0.0, to_s = 0.0;
};

/// Latency percentiles of one hop [us]; NaN when not measured.
struct Percentiles {
  double p50 = kNotMeasured, p99 = kNotMeasured, max = kNotMeasured;
};

/// What the run measured of one robot; NaN for what it did not measure (no monitor report,
/// a lockstep recording without the real-time columns, the leader's tracking error).
struct RobotMeasures {
  int id = 0;
  int target = -1;                       ///< -1: the leader
  double nearest_m = kNotMeasured;       ///< closest approach to any other robot
  double converged_at_s = kNotMeasured;  ///< first time |e| stayed in the band for the hold time
  double max_error_m = kNotMeasured;     ///< max |e| to the true reference from converged_at_s on
  double rms_error_m = kNotMeasured;     ///< RMS of the same
  double final_error_m = kNotMeasured;   ///< |e| at the last row
  double string_ratio = kNotMeasured;    ///< spacing L2 over the target's (NaN behind the leader)
  std::size_t rows = 0;
  double late_steps = kNotMeasured;  ///< rows with late = 1 (real-time recording)
  std::vector<Interval> braked, held, late;
  // From the monitor's report.
  double deadline_misses = kNotMeasured;  ///< stale events the monitor saw
  double dropped_samples = kNotMeasured;  ///< bad samples at the monitor + states dropped at the
                                          ///< robot + its commands dropped at the world
  Percentiles state_hop, cmd_hop, loop;
};

struct RunMeasures {
  std::vector<RobotMeasures> robots;  ///< in the recording's order
  std::size_t steps = 0;
  double sim_time_s = 0.0;
  double closest_m = kNotMeasured;
  bool realtime_columns = false;  ///< the recording has answered_seq, late, braking
  bool monitor_report = false;
};

/// Builds the summary as JSON text (pretty) and a human-readable table. Throws
/// std::runtime_error naming a file that cannot be read. Without the monitor's JSON the
/// summary says so ("monitor_report" in the JSON, a line in the table); a recording whose
/// last row was cut (a world killed mid-write) is read up to its last complete row and
/// "cut_rows" counts what was left out. Held intervals: rows whose applied command answered
/// state 0 after the robot had answered a later one (a HOLD answers no state).
struct Summary {
  std::string json;
  std::string table;
  RunMeasures measures;
};
Summary summarize(const SummaryInputs& in);

/// The first time from which every |e| stays below `band` for at least `hold_s` (or to the
/// last sample); NaN when it never does. NaN samples are outside the band.
double converged_at(const std::vector<double>& t, const std::vector<double>& e, double band,
                    double hold_s);

}  // namespace twr::launch
