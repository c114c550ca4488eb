// twr-paper: the paper's section IV in one command. Runs the nine controllers of Tables I
// and II on the paper scenario, prints settling time, overshoot and IAE of each error
// beside the paper's figures, writes the recordings and draws Figures 2-7 as PNG.

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli/version.hpp"
#include "core/controllers.hpp"
#include "sim_world/paper.hpp"
#include "sim_world/plots.hpp"

namespace {

std::string fixed(double v, int digits) {
  if (std::isnan(v)) return "never";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::string table(const std::vector<twr::sim::PaperRun>& runs, double band, double dt) {
  std::ostringstream out;
  out << "Paper scenario (section IV), dt = " << dt << " s. Settling time t_s: first time "
      << "after which |e| < " << band << " (m or rad) for good. Overshoot: largest excursion "
      << "past zero. IAE: integral of |e| dt.\n\n"
      << "| ctrl | t_s x_e [s] | t_s y_e [s] | t_s psi_e [s] | paper t_s x, y, psi [s] "
      << "| overshoot x_e [m] | y_e [m] | psi_e [rad] | IAE x_e [m s] | y_e [m s] "
      << "| psi_e [rad s] | max final abs error |\n"
      << "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : runs) {
    const auto paper = twr::sim::paper_reported_settling(r.controller);
    const std::string reported =
        paper ? fixed(paper->x_e, 1) + ", " + fixed(paper->y_e, 1) + ", " + fixed(paper->psi_e, 1)
              : "not reported";
    char final_err[32];
    std::snprintf(final_err, sizeof final_err, "%.1e",
                  std::max({r.x_e.final_abs, r.y_e.final_abs, r.psi_e.final_abs}));
    out << "| " << r.controller << " | " << fixed(r.x_e.settling_time, 3) << " | "
        << fixed(r.y_e.settling_time, 3) << " | " << fixed(r.psi_e.settling_time, 3) << " | "
        << reported << " | " << fixed(r.x_e.overshoot, 3) << " | " << fixed(r.y_e.overshoot, 3)
        << " | " << fixed(r.psi_e.overshoot, 3) << " | " << fixed(r.x_e.iae, 3) << " | "
        << fixed(r.y_e.iae, 3) << " | " << fixed(r.psi_e.iae, 3) << " | " << final_err
        << " |\n";
  }
  return out.str();
}

void write_csv(const std::string& path, const twr::sim::PaperRun& run) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw std::runtime_error("cannot write " + path);
  std::fprintf(f, "%s\n", twr::sim::kCsvHeader);
  for (const auto& row : run.rows) twr::sim::write_csv_row(f, row);
  const bool bad = std::ferror(f) != 0;
  if (std::fclose(f) != 0 || bad) throw std::runtime_error("writing " + path + " failed");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "twr-paper: reproduce section IV of the paper (nine controllers, table, Figures 2-7)"};
  twr::cli::add_version_flag(app, "twr-paper");
  std::string out_dir = "out/paper";
  double dt = 0.001;
  double band = 0.01;
  bool no_plots = false;
  app.add_option("--out-dir", out_dir, "where the CSVs, table.md and PNGs go")
      ->capture_default_str();
  app.add_option("--dt", dt, "world step [s]")->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--band", band, "settling band on |e| [m or rad]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_flag("--no-plots", no_plots, "skip the PNG figures (no gnuplot needed)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }

  try {
    std::filesystem::create_directories(out_dir);
    std::vector<twr::sim::PaperRun> runs;
    for (auto name : twr::core::paper_controller_names()) {
      std::fprintf(stderr, "twr-paper: running %.*s ...\n", static_cast<int>(name.size()),
                   name.data());
      runs.push_back(twr::sim::run_paper(std::string(name), dt, band));
      write_csv(out_dir + "/paper_" + std::string(name) + ".csv", runs.back());
      runs.back().rows.clear();  // the CSV has them; keep memory flat
    }
    const std::string text = table(runs, band, dt);
    std::fputs(text.c_str(), stdout);
    std::ofstream(out_dir + "/table.md") << text;
    if (!no_plots) {
      using twr::sim::FigureSpec;
      twr::sim::draw_figures(
          out_dir,
          {
              {"fig2_paths_low_damping.png", "Fig. 2: paths, low damping (1a, 1b, 1c)",
               {"1a", "1b", "1c"}, true},
              {"fig3_errors_low_damping.png", "Fig. 3: posture errors, low damping",
               {"1a", "1b", "1c"}, false},
              {"fig4_paths_high_damping.png", "Fig. 4: paths, high damping (2a, 2b, 2c) vs 1b",
               {"1b", "2a", "2b", "2c"}, true},
              {"fig5_errors_high_damping.png", "Fig. 5: posture errors, high damping vs 1b",
               {"1b", "2a", "2b", "2c"}, false},
              {"fig6_paths_gas.png", "Fig. 6: paths, GAS (3a, 3b, 3c) vs LAS 2c",
               {"2c", "3a", "3b", "3c"}, true},
              {"fig7_errors_gas.png", "Fig. 7: posture errors, GAS vs LAS 2c",
               {"2c", "3a", "3b", "3c"}, false},
          });
      std::fprintf(stderr, "twr-paper: figures fig2..fig7 written to %s\n", out_dir.c_str());
    }
    std::fprintf(stderr, "twr-paper: table and recordings written to %s\n", out_dir.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "twr-paper: error: %s\n", e.what());
    return 1;
  }
}
