#pragma once
// Latencies from a DDS monitor's CSV: one row per state or command sample it saw.

#include <cstddef>
#include <string>
#include <vector>

namespace twr::plot {

/// The monitor's columns. Stamps are CLOCK_MONOTONIC [ns]; answers_stamp_ns is, on a cmd
/// row, the stamp of the state the command answers.
inline constexpr const char* kMonitorCsvHeader =
    "kind,robot,seq,answers_seq,sim_time,stamp_ns,answers_stamp_ns,recv_ns,x,y,psi,u,r,x_e,"
    "y_e,psi_e";

/// Latencies [us], one entry per row that had the stamps.
struct LatencySamples {
  std::vector<double> state_hop;  ///< state rows: recv_ns - stamp_ns
  std::vector<double> cmd_hop;    ///< cmd rows: recv_ns - stamp_ns
  std::vector<double> loop;       ///< cmd rows: recv_ns - answers_stamp_ns (state out to
                                  ///< its command back)
};

/// Reads a monitor CSV. The header must begin with kMonitorCsvHeader. A row with an empty
/// (or non-positive, i.e. unset) stamp contributes nothing to the series that needs it. Throws std::runtime_error naming
/// the file (and line): missing file, a header that is not the monitor's (expected and
/// found), a wrong field count, a kind other than state or cmd, a stamp that is not an
/// integer, or no latency at all.
LatencySamples read_latency(const std::string& path);

/// Nearest-rank percentiles of a series.
struct Percentiles {
  std::size_t n = 0;
  double p50 = 0.0;
  double p99 = 0.0;
  double max = 0.0;
};

/// The p-th percentile is the smallest sample with at least p % of the samples at or below
/// it: sorted[ceil(p n / 100) - 1]. All zero for an empty series.
Percentiles percentiles(std::vector<double> samples);

}  // namespace twr::plot
