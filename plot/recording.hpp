#pragma once
// A world recording read back for plotting: the offline runner's CSV (`twr-sim --offline
// --csv`), a lockstep `--record`, or a real-time `--record` (three further columns).

#include <string>
#include <vector>

namespace twr::plot {

/// One robot at one step.
struct Sample {
  double t = 0.0;      ///< [s]
  double x = 0.0;      ///< [m]
  double y = 0.0;      ///< [m]
  double psi = 0.0;    ///< [rad]
  double u = 0.0;      ///< [m/s] over the step that ended at t
  double r = 0.0;      ///< [rad/s]
  double x_e = 0.0;    ///< body-frame error to the reference [m]; NaN when the row has none
  double y_e = 0.0;    ///< [m]; NaN when the row has none
  double psi_e = 0.0;  ///< [rad]; NaN when the row has none
  // The real-time recording's columns; -1 where the recording has none (lockstep, offline).
  long long answered_seq = -1;  ///< the state seq the applied command answered; -1 before any
  int late = -1;                ///< 1: the applied command was late for this step
  int braking = -1;             ///< 1: the robot was braked for a stale command
};

/// Every row of one robot, in file order.
struct RobotTrack {
  int id = 0;
  int target = -1;  ///< the robot it tracks; -1 for a leader (empty target column)
  std::vector<Sample> samples;
};

struct Recording {
  std::string path;
  std::vector<std::string> extra_columns;  ///< after psi_e, e.g. answered_seq,late,braking
  std::vector<RobotTrack> robots;          ///< in order of first appearance
  std::size_t cut_rows = 0;  ///< rows left out at the end: the last line had no end of line
  std::string cut;  ///< an MCAP recording cut short (a recorder killed): what was left out
  std::vector<std::string> skipped;  ///< an MCAP recording's chunks that could not be read
};

/// Reads a recording. The header must begin with the columns of twr::sim::kCsvHeader; any
/// further columns are accepted; the real-time world's (answered_seq, late, braking) are read
/// into the samples, others ignored. Throws
/// std::runtime_error naming the file, and the line for a bad row: a missing file, a
/// header that is not a recording (expected and found), a row whose field count differs
/// from the header's, a field that is not a number, or a file with no rows. A last line
/// without its end of line (a writer killed mid-row) is left out and counted in cut_rows.
/// An MCAP recording (twr-monitor --mcap, a file beginning with the MCAP magic) is read
/// too: one row per robot per world step (its state, and its command's errors for that
/// step); one cut short is read to its last whole chunk and `cut` says what was left out.
Recording read_recording(const std::string& path);

/// The MCAP part of read_recording(). Throws std::runtime_error naming the file.
bool is_mcap_file(const std::string& path);
Recording read_mcap_recording(const std::string& path);

}  // namespace twr::plot
