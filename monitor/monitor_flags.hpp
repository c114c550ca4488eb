#pragma once
// twr-monitor's flags: the parser setup the program uses, and the argv a launcher gives
// it, so that the two cannot drift (tests/launch's round trip).

#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

#include "cli/dds_flags.hpp"
#include "monitor/model.hpp"

namespace twr::monitor {

/// Every twr-monitor flag, as parsed.
struct MonitorFlags {
  cli::DdsFlags dds;
  bool headless = false, until_finished = false, ascii = false;
  std::optional<double> duration;  ///< wall clock [s]
  std::string json_path, csv_path, mcap_path, mcap_compression = "zstd";
  double mcap_chunk_ms = 100;
  Thresholds thresholds;
  bool state_batch = false;  ///< --state-batch
};
void add_monitor_flags(CLI::App& app, MonitorFlags& flags);

/// What a launcher sets of the monitor.
struct MonitorOptions {
  bool headless = false, until_finished = false;
  std::string json_path, csv_path, mcap_path;  ///< empty: none
  cli::DdsFlags dds;
  bool state_batch = false;  ///< --state-batch
  bool operator==(const MonitorOptions&) const = default;
};
/// twr-monitor's argv for `o` (without the program).
std::vector<std::string> monitor_args(const MonitorOptions& o);
MonitorOptions monitor_options_of(const MonitorFlags& f);

}  // namespace twr::monitor
