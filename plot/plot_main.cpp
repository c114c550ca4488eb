// twr-plot: PNG figures of a world recording (paths, posture errors, distance to the
// reference) and of a DDS monitor's latencies, drawn by gnuplot from a script that is kept
// beside them.

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>

#include "cli/version.hpp"
#include "plot/figures.hpp"
#include "plot/latency.hpp"
#include "plot/recording.hpp"

namespace {

namespace fs = std::filesystem;

// run.csv -> run-plots, beside it.
std::string default_out_dir(const std::string& input) {
  fs::path p(input);
  p.replace_extension();
  p += "-plots";
  return p.string();
}

void print_latency(const twr::plot::LatencySamples& lat) {
  std::printf("%-12s %9s %12s %12s %12s\n", "latency", "n", "p50 [us]", "p99 [us]", "max [us]");
  const std::pair<const char*, const std::vector<double>*> rows[] = {
      {"state hop", &lat.state_hop}, {"cmd hop", &lat.cmd_hop}, {"loop", &lat.loop}};
  for (const auto& [name, series] : rows) {
    const twr::plot::Percentiles p = twr::plot::percentiles(*series);
    if (p.n == 0) {
      std::printf("%-12s %9d %12s %12s %12s\n", name, 0, "-", "-", "-");
    } else {
      std::printf("%-12s %9zu %12.1f %12.1f %12.1f\n", name, p.n, p.p50, p.p99, p.max);
    }
  }
}

void describe(const twr::plot::Recording& rec) {
  std::string robots;
  for (const auto& r : rec.robots) {
    robots += (robots.empty() ? "" : ", ") + std::to_string(r.id) +
              (r.target < 0 ? " leader" : " -> " + std::to_string(r.target));
  }
  const auto& s = rec.robots.front().samples;
  std::fprintf(stderr, "twr-plot: %s: %zu robots (%s), t %g..%g s, %zu rows each\n",
               rec.path.c_str(), rec.robots.size(), robots.c_str(), s.front().t, s.back().t,
               s.size());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "twr-plot: PNG figures of a world recording (twr-sim --offline --csv, or --record of a "
      "lockstep or real-time run) and of a DDS monitor's latency CSV, drawn by gnuplot"};
  twr::cli::add_version_flag(app, "twr-plot");
  app.footer(
      "Writes into the output directory:\n"
      "  paths.png     every robot's path (equal axis scales; leader black; start and end "
      "marked)\n"
      "  errors.png    x_e, y_e, psi_e of each follower against time (3 panels)\n"
      "  distance.png  each follower's distance to its reference, hypot(x_e, y_e), log scale\n"
      "  latency.png   with --latency: histograms of state hop, command hop and loop latency;\n"
      "                p50/p99/max of each are printed on stdout\n"
      "  plots.gp      the gnuplot script (edit, then: cd DIR && gnuplot plots.gp), and data/");
  std::string recording_path;
  std::string latency_path;
  std::string out_dir;
  std::string gnuplot = "gnuplot";
  app.add_option("recording", recording_path,
                 "world recording CSV (t,robot,target,x,y,psi,u,r,x_e,y_e,psi_e[,...]) or an MCAP "
                 "recording (twr-monitor --mcap, a convoy's recording.mcap)")
      ->type_name("FILE");
  app.add_option("--latency", latency_path,
                 "monitor CSV (kind,robot,seq,answers_seq,sim_time,stamp_ns,answers_stamp_ns,"
                 "recv_ns,...) to draw latency.png from")
      ->type_name("FILE");
  app.add_option("--out-dir", out_dir,
                 "where the PNGs, plots.gp and data/ go (default: beside the input, "
                 "run.csv -> run-plots/)")
      ->type_name("DIR");
  app.add_option("--gnuplot", gnuplot, "gnuplot program (a name in PATH or a path)")
      ->type_name("PROGRAM")
      ->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  if (recording_path.empty() && latency_path.empty()) {
    std::fprintf(stderr, "twr-plot: error: give a recording, --latency FILE, or both (see --help)\n");
    return 2;
  }

  try {
    std::optional<twr::plot::Recording> recording;
    std::optional<twr::plot::LatencySamples> latency;
    if (!recording_path.empty()) {
      recording = twr::plot::read_recording(recording_path);
      describe(*recording);
      if (recording->cut_rows > 0) {
        std::fprintf(stderr, "twr-plot: %s: the last row was cut (the writer stopped mid-row): %zu row left out\n",
                     recording_path.c_str(), recording->cut_rows);
      }
      if (!recording->cut.empty()) {
        std::fprintf(stderr, "twr-plot: %s: cut short: %s\n", recording_path.c_str(),
                     recording->cut.c_str());
      }
      for (const std::string& s : recording->skipped) {
        std::fprintf(stderr, "twr-plot: %s: skipped %s\n", recording_path.c_str(), s.c_str());
      }
    }
    if (!latency_path.empty()) latency = twr::plot::read_latency(latency_path);
    if (out_dir.empty()) out_dir = default_out_dir(recording ? recording_path : latency_path);

    const std::vector<std::string> pngs = twr::plot::write_plots(
        {recording ? &*recording : nullptr, latency ? &*latency : nullptr, latency_path, out_dir});
    if (recording && pngs.size() == (latency ? 2u : 1u)) {
      std::fprintf(stderr, "twr-plot: no follower in the recording: errors.png and distance.png "
                           "are not drawn\n");
    }
    twr::plot::run_gnuplot(out_dir, gnuplot);
    if (latency) print_latency(*latency);
    std::string list;
    for (const std::string& png : pngs) list += (list.empty() ? "" : ", ") + png;
    std::fprintf(stderr, "twr-plot: wrote %s in %s (script %s)\n", list.c_str(), out_dir.c_str(),
                 twr::plot::kScriptName);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "twr-plot: error: %s\n", e.what());
    return 1;
  }
}
