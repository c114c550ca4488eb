#include "bench/twr_bench/sweep_plot.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>

#include "plot/figures.hpp"

namespace twr::bench {

namespace fs = std::filesystem;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::ofstream open_out(const fs::path& p) {
  std::ofstream f(p);
  if (!f) throw std::runtime_error("cannot write " + p.string());
  f.precision(9);
  return f;
}

// "NaN" is gnuplot's missing value.
std::string value(double v) {
  if (!std::isfinite(v)) return "NaN";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

// Columns: the grid value, then rms and max [mm] of each curve in turn.
void write_axis(const fs::path& p, const std::vector<SweepPoint>& points, const std::vector<Curve>& curves,
                const std::string& axis, const std::vector<double>& values) {
  std::ofstream f = open_out(p);
  f << "# " << axis;
  for (const Curve& c : curves) f << " '" << c.name() << " rms' '" << c.name() << " max'";
  f << "\n";
  for (const double v : values) {
    f << value(v);
    for (const Curve& c : curves) {
      const SweepPoint* pt = find_point(points, axis, c, v, false);
      const bool ok = pt && pt->error.empty();
      f << " " << value(ok ? pt->score.worst_rms_error * 1000.0 : kNaN) << " "
        << value(ok ? pt->score.worst_max_error * 1000.0 : kNaN);
    }
    f << "\n";
  }
}

void axis_plot(std::ostream& gp, const std::string& png, const std::string& data, const std::string& xlabel,
               const std::vector<Curve>& curves, const std::string& title) {
  gp << "reset\nset terminal pngcairo size 1200,500 font ',11'\nset output '" << png << "'\n"
     << "set multiplot layout 1,2 title \"" << title << "\"\n"
     << "set grid\nset key top left\nset logscale y\nset xlabel '" << xlabel << "'\n";
  for (const char* what : {"rms", "max"}) {
    const int offset = std::string(what) == "rms" ? 0 : 1;
    gp << "set ylabel '" << what << " error to the true reference [mm]'\nplot ";
    for (std::size_t i = 0; i < curves.size(); ++i) {
      gp << (i ? ", " : "") << "'" << data << "' using 1:" << (2 + 2 * i + static_cast<std::size_t>(offset))
         << " with linespoints lw 2 title '" << curves[i].name() << "'";
    }
    gp << "\n";
  }
  gp << "unset multiplot\n";
}

}  // namespace

const SweepPoint* find_point(const std::vector<SweepPoint>& points, const std::string& axis, const Curve& curve,
                             double value, bool realtime) {
  for (const SweepPoint& p : points) {
    if (p.axis != axis || p.controller != curve.controller || p.compensate != curve.compensate ||
        p.realtime != realtime) {
      continue;
    }
    if ((axis == "delay" ? p.delay_ms : p.loss_pct) == value) return &p;
  }
  return nullptr;
}

StabilityLimit stability_limit(const std::vector<SweepPoint>& points, const std::string& axis, const Curve& curve,
                               const std::vector<double>& values) {
  StabilityLimit out{kNaN, kNaN};
  for (const double v : values) {
    const SweepPoint* p = find_point(points, axis, curve, v, false);
    if (!p || !p->error.empty()) continue;  // a failed run says nothing either way
    if (!p->stable) {
      out.first_unstable = v;
      return out;
    }
    out.stable_up_to = v;
  }
  return out;
}

std::vector<std::string> write_sweep_plots(const std::string& dir, const std::vector<SweepPoint>& points,
                                           const std::vector<Curve>& curves, const SweepOptions& o) {
  fs::create_directories(dir);
  const fs::path d(dir);
  write_axis(d / "sweep_delay.dat", points, curves, "delay", o.delays_ms);
  write_axis(d / "sweep_loss.dat", points, curves, "loss", o.losses_pct);
  std::ofstream gp = open_out(d / plot::kScriptName);
  std::vector<std::string> pngs{"sweep_delay.png", "sweep_loss.png"};
  const std::string chain = std::to_string(o.followers) + " followers on a figure eight, lockstep dt " +
                            value(o.dt) + " s";
  axis_plot(gp, pngs[0], "sweep_delay.dat", "added input delay [ms]", curves,
            "Tracking error against input delay (" + chain + ")");
  axis_plot(gp, pngs[1], "sweep_loss.dat", "input states lost [%]", curves,
            "Tracking error against input loss (" + chain + ")");
  bool any_string = false;
  {
    // Per run, a block: position, L2 norm and peak of x_e, and their ratios to the target's.
    std::ofstream f = open_out(d / "string_stability.dat");
    int block = 0;
    for (const SweepPoint& p : points) {
      if (p.axis != "string" || !p.error.empty()) continue;
      f << (block++ ? "\n\n" : "") << "# " << p.policy << " " << p.controller << " delay " << p.delay_ms
        << (p.compensate ? " comp" : "") << (p.realtime ? " realtime" : "") << "\n";
      for (const plot::FollowerScore& s : p.score.followers) {
        f << s.position << " " << value(s.spacing_l2) << " " << value(s.peak_x_e) << " " << value(s.string_ratio)
          << " " << value(s.peak_ratio) << "\n";
      }
      any_string = true;
    }
  }
  if (any_string) {
    const auto series = [&](std::ostream& out, int column) {
      int block = 0;
      const char* sep = "";
      for (const SweepPoint& p : points) {
        if (p.axis != "string" || !p.error.empty()) continue;
        out << sep << "'string_stability.dat' index " << block++ << " using 1:" << column
            << " with linespoints lw 2 " << (p.policy == "headway" ? "dt 1" : "dt 3") << " title '" << p.policy
            << ", " << p.controller << ", " << p.delay_ms << " ms" << (p.compensate ? " +comp" : "")
            << (p.realtime ? " (real time)" : "") << "'";
        sep = ", ";
      }
    };
    const std::string robots = std::to_string(o.string_followers + 1);
    pngs.push_back("string_stability.png");
    gp << "reset\nset terminal pngcairo size 1000,560 font ',11'\nset output 'string_stability.png'\n"
       << "set grid\nset key outside right\nset logscale y\nset xlabel 'position in the chain'\n"
       << "set ylabel 'spacing error ||x_e||_2 [m s^{0.5}]'\n"
       << "set title 'Spacing error along the chain: " << robots << " robots, stop-and-go leader'\nplot ";
    series(gp, 2);
    gp << "\n";
    pngs.push_back("string_ratio.png");
    gp << "reset\nset terminal pngcairo size 1000,560 font ',11'\nset output 'string_ratio.png'\n"
       << "set grid\nset key outside right\nset xlabel 'position in the chain'\n"
       << "set ylabel '||e_i||_2 / ||e_{i-1}||_2'\n"
       << "set title 'String stability: spacing error L2 ratio per link, " << robots
       << " robots, stop-and-go leader'\nplot 1 with lines dt 2 lc 'black' title 'ratio 1', ";
    series(gp, 4);
    gp << "\n";
  }
  gp.close();
  plot::run_gnuplot(dir);
  return pngs;
}

}  // namespace twr::bench
