#include "design/maps.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "plot/figures.hpp"

namespace twr::design {
namespace {

namespace fs = std::filesystem;

constexpr double kDeg = 180.0 / core::kPi;

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

void write_file(const fs::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  out.close();
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

std::string run_file(const RoaRun& r, const char* what) {
  return "data/roa_" + r.controller + "_" + std::string(reference_name(r.reference)) + "_" + what +
         ".dat";
}

// One block (separated by two blank lines, gnuplot's `index`) per slice: x_e y_e class.
std::string xy_data(const RoaResult& res, const std::vector<int>& layers) {
  std::ostringstream out;
  out << "# x_e[m] y_e[m] class; one block per psi_e layer\n";
  const Grid& g = res.grid;
  for (int k : layers) {
    out << "# psi_e = " << num(g.psi(k) * kDeg) << " deg\n";
    for (int j = 0; j < g.n_xy; ++j) {
      for (int i = 0; i < g.n_xy; ++i) {
        out << num(g.x(i)) << ' ' << num(g.x(j)) << ' ' << cell_class(res.cells[g.index(i, j, k)])
            << '\n';
      }
    }
    out << "\n\n";
  }
  return out.str();
}

// y_e psi_e[deg] class at the x_e column nearest 0.
std::string psi_y_data(const RoaResult& res) {
  const Grid& g = res.grid;
  const int i0 = g.n_xy / 2;
  std::ostringstream out;
  out << "# y_e[m] psi_e[deg] class at x_e = " << num(g.x(i0)) << " m\n";
  for (int k = 0; k < g.n_psi; ++k) {
    for (int j = 0; j < g.n_xy; ++j) {
      out << num(g.x(j)) << ' ' << num(g.psi(k) * kDeg) << ' '
          << cell_class(res.cells[g.index(i0, j, k)]) << '\n';
    }
  }
  return out.str();
}

const char* kPalette =
    "set palette maxcolors 5\n"
    "set palette defined (0 '#1a9850', 1 '#a6d96a', 2 '#d73027', 3 '#fdae61', 4 '#404040')\n"
    "set cbrange [-0.5:4.5]\nunset colorbox\n";

// For a gnuplot double-quoted string, where a backslash-n breaks the line.
const char* kLegend =
    "dark green: converged; light green: converged, command outside the envelope\\n"
    "red: not converged; orange: not converged, outside the envelope; grey: no command";

std::string subtitle(const RoaRun& r) {
  const RoaResult& res = r.result;
  char buf[160];
  std::snprintf(buf, sizeof buf, "%s on %s: %.1f%% converge", r.controller.c_str(),
                std::string(reference_name(r.reference)).c_str(), 100.0 * res.fraction_converged());
  return buf;
}

}  // namespace

int cell_class(const RunResult& r) {
  if (r.outcome == Outcome::kNoCommand) return 4;
  return (r.outcome == Outcome::kConverged ? 0 : 2) + (r.saturated ? 1 : 0);
}

std::vector<std::string> draw_roa_maps(const std::string& dir, const std::vector<RoaRun>& runs,
                                       const std::vector<double>& slices,
                                       const std::string& gnuplot) {
  if (runs.empty()) throw std::invalid_argument("no runs to draw");
  const fs::path out = dir;
  std::error_code ec;
  fs::create_directories(out / "data", ec);
  if (ec)
    throw std::runtime_error("cannot create " + (out / "data").string() + ": " + ec.message());

  std::vector<ReferenceKind> refs;
  std::vector<std::string> controllers;
  for (const RoaRun& r : runs) {
    if (std::find(refs.begin(), refs.end(), r.reference) == refs.end()) refs.push_back(r.reference);
    if (std::find(controllers.begin(), controllers.end(), r.controller) == controllers.end()) {
      controllers.push_back(r.controller);
    }
  }
  const Grid& g = runs.front().result.grid;
  std::vector<int> layers;
  for (double s : slices) layers.push_back(g.nearest_psi(s));

  std::ostringstream gp;
  gp << "# Drawn by twr-design roa; rerun with: cd " << dir << " && gnuplot " << plot::kScriptName
     << "\n";
  std::vector<std::string> pngs;
  const std::string range = "[" + num(-g.radius) + ":" + num(g.radius) + "]";
  for (ReferenceKind ref : refs) {
    std::vector<const RoaRun*> rows;
    for (const RoaRun& r : runs) {
      if (r.reference == ref) rows.push_back(&r);
    }
    const std::string png = "roa_" + std::string(reference_name(ref)) + "_xy.png";
    pngs.push_back(png);
    gp << "reset\n"
       << kPalette << "set terminal pngcairo size " << 240 * layers.size() + 60 << ","
       << 250 * rows.size() + 110 << " font ',9'\nset output '" << png << "'\n"
       << "set size ratio -1\nset xrange " << range << "\nset yrange " << range << "\n"
       << "set xlabel 'x_e [m]'\nset ylabel 'y_e [m]'\nset tics out\nset xtics "
       << num(g.radius / 2) << "\nset ytics " << num(g.radius / 2) << "\n"
       << "set multiplot layout " << rows.size() << "," << layers.size() << " title \""
       << "Region of attraction, reference " << reference_name(ref) << ": x_e-y_e at psi_e "
       << "layers\\n"
       << kLegend << "\" font ',9'\n";
    for (const RoaRun* r : rows) {
      const std::string file = run_file(*r, "xy");
      write_file(out / file, xy_data(r->result, layers));
      for (std::size_t s = 0; s < layers.size(); ++s) {
        gp << "set title \"" << (s == 0 ? subtitle(*r) : std::string(" "))
           << "\\npsi_e = " << num(std::round(g.psi(layers[s]) * kDeg * 10.0) / 10.0) << " deg\"\n"
           << "plot '" << file << "' index " << s << " using 1:2:3 with image notitle\n";
      }
    }
    gp << "unset multiplot\n";
  }
  // psi_e-y_e: a row per reference, a column per controller.
  const std::string png = "roa_psi_y.png";
  pngs.push_back(png);
  gp << "reset\n"
     << kPalette << "set terminal pngcairo size " << 380 * controllers.size() + 120 << ","
     << 300 * refs.size() + 110 << " font ',9'\nset output '" << png << "'\n"
     << "set xrange " << range << "\nset yrange [-180:180]\nset ytics 45\nset tics out\n"
     << "set xlabel 'y_e [m]'\nset ylabel 'psi_e [deg]'\n"
     << "set multiplot layout " << refs.size() << "," << controllers.size()
     << " title \"Region of attraction: psi_e-y_e at x_e = " << num(g.x(g.n_xy / 2)) << " m\\n"
     << kLegend << "\" font ',9'\n";
  for (ReferenceKind ref : refs) {
    for (const std::string& c : controllers) {
      for (const RoaRun& r : runs) {
        if (r.reference != ref || r.controller != c) continue;
        const std::string file = run_file(r, "psi_y");
        write_file(out / file, psi_y_data(r.result));
        gp << "set title '" << subtitle(r) << "'\nplot '" << file
           << "' using 1:2:3 with image notitle\n";
      }
    }
  }
  gp << "unset multiplot\n";
  write_file(out / plot::kScriptName, gp.str());
  plot::run_gnuplot(dir, gnuplot);
  return pngs;
}

std::string draw_step_response(const std::string& dir, const GainsReport& report,
                               const StepResponse& s, const std::string& gnuplot) {
  const fs::path out = dir;
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throw std::runtime_error("cannot create " + out.string() + ": " + ec.message());
  std::ostringstream data;
  data << "# t[s] x_step[m] y_step[m] -psi_e[rad]\n";
  for (std::size_t k = 0; k < s.t.size(); ++k) {
    data << num(s.t[k]) << ' ' << num(s.x_step[k]) << ' ' << num(s.y_step[k]) << ' '
         << num(s.psi[k]) << '\n';
  }
  write_file(out / "step.dat", data.str());
  const std::string png = "step_response.png";
  std::ostringstream gp;
  gp << "# Drawn by twr-design gains --plot; rerun with: cd " << dir << " && gnuplot "
     << plot::kScriptName << "\nset terminal pngcairo size 800,500 font ',10'\nset output '" << png
     << "'\nset title 'Step response of the linearised closed loop, eq. (22): tau = "
     << num(report.spec.tau) << " s, zeta = " << num(report.spec.zeta)
     << ", omega_n = " << num(report.spec.omega_n) << " rad/s, u_b = " << num(report.spec.u_design)
     << " m/s'\nset xlabel 't [s]'\nset grid\nset key right\n"
     << "set arrow from graph 0, first 1 to graph 1, first 1 nohead dt 2 lc rgb 'gray'\n"
     << "set ylabel '[m]'\nset y2label '[rad]'\nset ytics nomirror\nset y2tics\n"
     << "plot 'step.dat' using 1:2 with lines lw 2 title 'x step: 1 - x_e [m]', \\\n"
     << "  '' using 1:3 with lines lw 2 title 'y step: 1 - y_e [m]', \\\n"
     << "  '' using 1:4 axes x1y2 with lines lw 2 dt 2 title 'y step: -psi_e [rad] (right axis)'\n";
  write_file(out / plot::kScriptName, gp.str());
  plot::run_gnuplot(dir, gnuplot);
  return png;
}

}  // namespace twr::design
