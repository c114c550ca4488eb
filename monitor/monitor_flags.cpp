#include "monitor/monitor_flags.hpp"

namespace twr::monitor {

void add_monitor_flags(CLI::App& app, MonitorFlags& f) {
  app.add_flag("--headless", f.headless, "no dashboard: collect, then report (see --json)");
  app.add_option("--duration", f.duration, "stop after this many seconds (wall clock)")
      ->check(CLI::PositiveNumber);
  app.add_flag("--until-finished", f.until_finished, "stop once the world reports the run ended");
  app.add_option("--json", f.json_path, "write per-robot statistics as JSON at the end");
  app.add_option("--csv", f.csv_path, "write every state and command with its receive stamp");
  app.add_option("--mcap", f.mcap_path,
                 "record every sample of every twr/* topic (its CDR) into this MCAP file "
                 "(docs/recording.md)");
  app.add_option("--mcap-compression", f.mcap_compression, "chunk compression: none, zstd or lz4")
      ->capture_default_str();
  app.add_option("--mcap-chunk-ms", f.mcap_chunk_ms,
                 "close a chunk once it is this old: a monitor killed loses at most that [ms]")
      ->check(CLI::Range(1.0, 60000.0))
      ->capture_default_str();
  app.add_flag("--ascii", f.ascii, "ASCII glyphs only (default: Unicode in a UTF-8 locale)");
  app.add_option("--close-distance", f.thresholds.close_m,
                 "alert when robots are closer than this [m]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--lost-after", f.thresholds.lost_s,
                 "a robot with no state for this long is LOST [s]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_flag("--state-batch", f.state_batch,
               "read every robot's state from twr/world/states (twr-sim --state-batch)");
  cli::add_dds_flags(app, f.dds);
}

std::vector<std::string> monitor_args(const MonitorOptions& o) {
  std::vector<std::string> a;
  if (o.headless) a.push_back("--headless");
  if (o.until_finished) a.push_back("--until-finished");
  for (const auto& [flag, path] :
       {std::pair{"--json", &o.json_path}, std::pair{"--csv", &o.csv_path},
        std::pair{"--mcap", &o.mcap_path}}) {
    if (!path->empty()) a.insert(a.end(), {flag, *path});
  }
  if (o.state_batch) a.push_back("--state-batch");
  const std::vector<std::string> dds = cli::dds_args(o.dds);
  a.insert(a.end(), dds.begin(), dds.end());
  return a;
}

MonitorOptions monitor_options_of(const MonitorFlags& f) {
  return {f.headless, f.until_finished, f.json_path, f.csv_path, f.mcap_path, f.dds, f.state_batch};
}

}  // namespace twr::monitor
