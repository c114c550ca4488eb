// twr-monitor: watches a convoy on a DDS domain. A full-screen dashboard by default;
// --headless for scripts and tests (statistics as JSON at the end, every sample as CSV).

#include <CLI/CLI.hpp>
#include <clocale>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <optional>
#include <thread>

#include "cli/dds_flags.hpp"
#include "cli/exit_codes.hpp"
#include "cli/shutdown.hpp"
#include "cli/version.hpp"
#include "comm/clock.hpp"
#include "comm/transport.hpp"
#include "comm/version.hpp"
#include "monitor/dashboard.hpp"
#include "monitor/link.hpp"
#include "monitor/model.hpp"
#include "monitor/monitor_flags.hpp"
#include "monitor/report.hpp"
#include "recording/recorder.hpp"

namespace {

bool run_ended(const twr::monitor::Model& m) {
  const int s = m.run_state();
  return s == twr::RUN_FINISHED || s == twr::RUN_ABORTED;
}

bool utf8_terminal() {
  const char* cs = std::setlocale(LC_CTYPE, "");
  return cs != nullptr && (std::strstr(cs, "UTF-8") || std::strstr(cs, "utf8"));
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"twr-monitor: watch a convoy (every robot on the domain); writes nothing to it"};
  twr::cli::add_version_flag(app, "twr-monitor", twr::comm::fastdds_version());
  twr::monitor::MonitorFlags flags;
  twr::monitor::add_monitor_flags(app, flags);
  const twr::cli::DdsFlags& dds = flags.dds;
  const bool &headless = flags.headless, &until_finished = flags.until_finished, &ascii = flags.ascii;
  const std::optional<double>& duration = flags.duration;
  const std::string &json_path = flags.json_path, &csv_path = flags.csv_path, &mcap_path = flags.mcap_path,
                    &mcap_compression = flags.mcap_compression;
  const double& mcap_chunk_ms = flags.mcap_chunk_ms;
  const twr::monitor::Thresholds& th = flags.thresholds;
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return twr::cli::parse_exit(app, e);
  }
  if (!headless && !isatty(STDOUT_FILENO)) {
    std::fprintf(stderr, "twr-monitor: error: stdout is not a terminal; use --headless\n");
    return twr::cli::kExitConfig;
  }
  if (flags.state_batch && !dds.secure.empty()) {
    std::fprintf(stderr,
                 "twr-monitor: error: --state-batch with --secure '%s': the security permissions "
                 "grant states per robot topic (twr/<id>/state), not twr/world/states\n",
                 dds.secure.c_str());
    return twr::cli::kExitConfig;
  }
  if (headless && !duration && !until_finished) {
    std::fprintf(stderr, "twr-monitor: error: --headless needs --duration S or --until-finished\n");
    return twr::cli::kExitConfig;
  }
  const auto compression = twr::mcap::parse_compression(mcap_compression);
  if (!compression) {
    std::fprintf(stderr,
                 "twr-monitor: error: --mcap-compression must be none, zstd or lz4 (got '%s')\n",
                 mcap_compression.c_str());
    return twr::cli::kExitConfig;
  }
  try {
    twr::cli::install_shutdown_handlers();
    const bool unicode = !ascii && utf8_terminal();
    twr::monitor::Model model(th);
    std::optional<twr::monitor::SampleLog> log;
    if (!csv_path.empty()) log.emplace(csv_path);
    std::optional<twr::recording::Recorder> recorder;
    if (!mcap_path.empty()) {
      recorder.emplace(mcap_path,
                       twr::recording::RecorderOptions{
                           .compression = *compression,
                           .chunk_ns = static_cast<std::int64_t>(mcap_chunk_ms * 1e6),
                           .chunk_messages = 2000},
                       [] { return twr::comm::monotonic_ns(); });
    }
    twr::cli::apply_rt_flags(dds.rt);
    twr::monitor::Link link(dds.domain, twr::cli::transport(dds, "monitor"), model,
                            log ? &*log : nullptr, recorder ? &*recorder : nullptr,
                            flags.state_batch);
    const std::int64_t start = twr::comm::monotonic_ns();
    auto elapsed = [&] { return static_cast<double>(twr::comm::monotonic_ns() - start) * 1e-9; };
    std::optional<double> ended_at;
    auto done = [&] {
      if (twr::cli::shutdown_requested()) return true;
      if (duration && elapsed() >= *duration) return true;
      if (until_finished && run_ended(model)) {
        if (!ended_at) ended_at = elapsed();
        return elapsed() - *ended_at > 0.5;  // the last samples are still arriving
      }
      return false;
    };
    if (headless) {
      while (!done()) {
        link.sync();
        model.tick(twr::comm::monotonic_ns());
        if (recorder) recorder->tick();
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
      }
    } else {
      twr::monitor::Dashboard dash(dds.domain, !unicode);
      twr::monitor::Snapshot shown;
      while (!done()) {
        link.sync();
        const std::int64_t now = twr::comm::monotonic_ns();
        model.tick(now);
        if (recorder) recorder->tick();
        if (!dash.paused()) shown = model.snapshot(now);
        dash.draw(shown);
        if (!dash.handle_keys(100)) break;
      }
    }
    link.stop();  // no reader writes to the log or the model from here on
    model.tick(twr::comm::monotonic_ns());
    if (log) log->close();
    if (recorder) recorder->close();
    if (!json_path.empty()) {
      std::ofstream out(json_path);
      out << twr::monitor::json_report(model.snapshot(twr::comm::monotonic_ns()), dds.domain,
                                       elapsed())
          << "\n";
      if (!out) throw std::runtime_error("--json: writing '" + json_path + "' failed");
    }
    return 0;
  } catch (const twr::cli::BadFlag& e) {
    std::fprintf(stderr, "twr-monitor: error: %s\n", e.what());
    return twr::cli::kExitConfig;
  } catch (const std::exception& e) {
    return twr::cli::error_exit("twr-monitor", e);
  }
}
