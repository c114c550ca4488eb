#include "plot/figures.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace twr::plot {
namespace {

namespace fs = std::filesystem;

// Line colours: follower k (k = 1, 2, ...) uses line type k, so one robot has one colour in
// every figure; the leader is black. Okabe-Ito-like, without yellow and black.
constexpr const char* kColours[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7",
                                    "#E69F00", "#56B4E9", "#7F3C8D", "#8C564B"};

// A gnuplot single-quoted string: only ' needs escaping (doubled).
std::string quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    out += c;
    if (c == '\'') out += '\'';
  }
  return out + "'";
}

std::string number(double v) {
  if (std::isnan(v)) return "NaN";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

std::string fixed(double v, int digits) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

class Writer {
 public:
  explicit Writer(const fs::path& path) : path_(path), out_(path) {
    if (!out_) throw std::runtime_error("cannot write " + path.string());
  }
  std::ofstream& operator*() { return out_; }
  void close() {
    out_.close();
    if (!out_) throw std::runtime_error("writing " + path_.string() + " failed");
  }

 private:
  fs::path path_;
  std::ofstream out_;
};

std::string robot_file(const RobotTrack& r) { return "data/robot_" + std::to_string(r.id) + ".dat"; }

void write_robot_data(const fs::path& dir, const RobotTrack& r) {
  Writer w(dir / robot_file(r));
  *w << "# robot " << r.id << (r.target < 0 ? ", leader" : ", tracks " + std::to_string(r.target))
     << "\n# t[s] x[m] y[m] psi[rad] x_e[m] y_e[m] psi_e[rad] dist[m]\n";
  for (const Sample& s : r.samples) {
    *w << number(s.t) << ' ' << number(s.x) << ' ' << number(s.y) << ' ' << number(s.psi) << ' '
       << number(s.x_e) << ' ' << number(s.y_e) << ' ' << number(s.psi_e) << ' '
       << number(std::hypot(s.x_e, s.y_e)) << '\n';
  }
  w.close();
}

std::string robot_title(const RobotTrack& r) {
  return "robot " + std::to_string(r.id) +
         (r.target < 0 ? " (leader)" : " (tracks " + std::to_string(r.target) + ")");
}

// Line style of robot `r`, the k-th follower (k from 1) or a leader (k = 0).
std::string style(int k) { return k == 0 ? "lc rgb 'black'" : "lt " + std::to_string(k); }

struct Drawn {
  const RobotTrack* robot;
  int k;  // 0 for a leader, else the follower's number
};

// A canvas whose plot area has about the aspect of the paths (they are drawn to equal
// scales), plus room for the key on the right. [px]
std::pair<int, int> paths_canvas(const std::vector<Drawn>& robots) {
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  for (const Drawn& d : robots) {
    for (const Sample& s : d.robot->samples) {
      if (!std::isfinite(s.x) || !std::isfinite(s.y)) continue;
      x0 = std::min(x0, s.x), x1 = std::max(x1, s.x), y0 = std::min(y0, s.y), y1 = std::max(y1, s.y);
    }
  }
  // width / height, within 1:4 .. 4:1 (a straight run has no height at all)
  const double sx = x1 - x0, sy = y1 - y0;
  const double aspect = !(sx > 0.0 || sy > 0.0) ? 1.0 : std::clamp(sx / std::max(sy, 1e-9 * sx), 0.25, 4.0);
  constexpr int kFrameW = 400, kFrameH = 110;  // margins, ticks, labels and key
  int h = 800;
  int w = kFrameW + static_cast<int>((h - kFrameH) * aspect);
  if (w > 1600) {  // wide: fix the width, lower the height
    w = 1600;
    h = std::max(450, kFrameH + static_cast<int>((w - kFrameW) / aspect));
  }
  return {std::max(w, 700), h};
}

void write_paths(std::ostream& gp, const std::vector<Drawn>& robots, const std::string& name) {
  const auto [w, h] = paths_canvas(robots);
  gp << "\n# paths.png: every robot's path, equal axis scales; filled circle = start, open "
        "square = end\n"
     << "reset\nset terminal pngcairo size " << w << "," << h
     << " font ',11'\nset output 'paths.png'\n"
     << "set title " << quoted("paths: " + name) << " noenhanced\n"
     << "set xlabel 'x [m]'\nset ylabel 'y [m]'\nset size ratio -1\nset grid\n"
     << "set key outside right top noenhanced\nset offsets graph 0.03, graph 0.03, graph 0.03, "
        "graph 0.03\nplot \\\n";
  bool first = true;
  for (const Drawn& d : robots) {
    gp << (first ? "  " : ", \\\n  ") << quoted(robot_file(*d.robot)) << " using 2:3 with lines "
       << (d.k == 0 ? "lw 3 " : "lw 2 ") << style(d.k) << " title " << quoted(robot_title(*d.robot));
    first = false;
  }
  bool titled = false;
  for (const Drawn& d : robots) {
    gp << ", \\\n  " << quoted(robot_file(*d.robot)) << " every ::0::0 using 2:3 with points pt 7 "
       << "ps 1.6 " << style(d.k) << (titled ? " notitle" : " title 'start'");
    const std::size_t last = d.robot->samples.size() - 1;
    gp << ", \\\n  " << quoted(robot_file(*d.robot)) << " every ::" << last << "::" << last
       << " using 2:3 with points pt 4 ps 1.6 lw 2 " << style(d.k) << (titled ? " notitle" : " title 'end'");
    titled = true;
  }
  gp << "\n";
}

// Whether robot `r` has any posture error to draw (a short or cut recording can hold none:
// the world records a follower's error only once its commands carry one).
bool has_errors(const RobotTrack& r) {
  return std::any_of(r.samples.begin(), r.samples.end(), [](const Sample& s) { return std::isfinite(s.x_e); });
}
bool has_distance(const RobotTrack& r) {
  return std::any_of(r.samples.begin(), r.samples.end(), [](const Sample& s) {
    const double d = std::hypot(s.x_e, s.y_e);
    return std::isfinite(d) && d > 0.0;
  });
}

// A panel with nothing to draw: gnuplot refuses a plot whose points are all undefined, so
// draw a constant outside the fixed y range and say why in the panel.
void write_empty_panel(std::ostream& gp, const std::string& why, const char* yrange, const char* outside) {
  gp << "set yrange " << yrange << "\nset label 1 " << quoted(why) << " at graph 0.5, graph 0.5 center noenhanced\n"
     << "plot " << outside << " notitle\nunset label 1\nset autoscale y\n";
}

// "robot 3 (tracks 2), robot 4 (tracks 3): no error recorded", or "" if every one has one.
std::string without(const std::vector<Drawn>& followers, bool (*has)(const RobotTrack&), const char* what) {
  std::string list;
  for (const Drawn& d : followers) {
    if (!has(*d.robot)) list += (list.empty() ? "" : ", ") + robot_title(*d.robot);
  }
  return list.empty() ? list : list + ": " + what;
}

void write_errors(std::ostream& gp, const std::vector<Drawn>& followers, const std::string& name,
                  const std::string& t_range) {
  gp << "\n# errors.png: the body-frame posture error of each follower to its reference\n"
     << "reset\nset terminal pngcairo size 1000,1000 font ',11'\nset output 'errors.png'\n"
     << "set multiplot layout 3,1 title " << quoted("posture errors: " + name) << " noenhanced\n"
     << "set grid\nset key outside right top noenhanced\nset lmargin 12\nset rmargin 24\n"
     << "set xrange " << t_range << "\n";
  const std::string missing = without(followers, has_errors, "no error recorded");
  if (!missing.empty()) gp << "set title " << quoted(missing) << " noenhanced\n";
  const char* labels[] = {"x_e [m]", "y_e [m]", "{/Symbol y}_e [rad]"};
  for (int c = 0; c < 3; ++c) {
    gp << "set ylabel '" << labels[c] << "'\n"
       << (c == 2 ? "set xlabel 't [s]'\n" : "unset xlabel\n")
       << (c == 1 ? "unset key\n" : "");
    bool first = true;
    for (const Drawn& d : followers) {
      if (!has_errors(*d.robot)) continue;
      gp << (first ? "plot " : ", \\\n  ") << quoted(robot_file(*d.robot)) << " using 1:" << 5 + c
         << " with lines lw 2 " << style(d.k) << " title " << quoted(robot_title(*d.robot));
      first = false;
    }
    if (first) {
      write_empty_panel(gp, "no follower has a recorded error", "[-1:1]", "2");
    } else {
      gp << "\n";
    }
    if (c == 0) gp << "unset title\n";
  }
  gp << "unset multiplot\n";
}

void write_distance(std::ostream& gp, const std::vector<Drawn>& followers, const std::string& name,
                    const std::string& t_range) {
  gp << "\n# distance.png: each follower's distance to its reference, hypot(x_e, y_e); zero "
        "is left out (log axis)\n"
     << "reset\nset terminal pngcairo size 1000,600 font ',11'\nset output 'distance.png'\n"
     << "set title " << quoted("distance to reference: " + name) << " noenhanced\n"
     << "set xlabel 't [s]'\nset ylabel 'hypot(x_e, y_e) [m]'\nset logscale y\n"
     << "set format y '10^{%L}'\nset grid\nset key outside right top "
        "noenhanced\nset xrange " << t_range
     << "\n# Autoscaled, but not below 1e-15 m: under that is double rounding at metre scale\n"
        "set yrange [1e-15 < * : *]\n";
  const std::string missing = without(followers, has_distance, "no distance recorded");
  if (!missing.empty()) {
    gp << "set title " << quoted("distance to reference: " + name + "; " + missing) << " noenhanced\n";
  }
  bool first = true;
  for (const Drawn& d : followers) {
    if (!has_distance(*d.robot)) continue;
    gp << (first ? "plot " : ", \\\n  ") << quoted(robot_file(*d.robot))
       << " using 1:($8 > 0 ? $8 : 1/0) with lines lw 2 " << style(d.k) << " title "
       << quoted(robot_title(*d.robot));
    first = false;
  }
  if (first) {
    write_empty_panel(gp, "no follower has a recorded distance to its reference", "[1e-3:1]", "10");
  } else {
    gp << "\n";
  }
}

struct Series {
  const char* file;   // data file name, without data/
  const char* label;  // in the key and on stdout
  const std::vector<double>* us;
};

void write_latency(const fs::path& dir, std::ostream& gp, const LatencySamples& lat,
                   const std::string& name) {
  const Series series[] = {{"latency_state_hop.dat", "state hop", &lat.state_hop},
                           {"latency_cmd_hop.dat", "command hop", &lat.cmd_hop},
                           {"latency_loop.dat", "loop (state out, command in)", &lat.loop}};
  gp << "\n# latency.png: histograms of the latencies, log-spaced bins (binw in log10 of us)\n"
     << "reset\nset terminal pngcairo size 1000,600 font ',11'\nset output 'latency.png'\n"
     << "set title " << quoted("latency: " + name) << " noenhanced\n"
     << "set xlabel 'latency [µs]'\nset ylabel 'samples per bin'\nset logscale xy\n"
     << "set grid\nset key top right noenhanced\nset yrange [0.8:*]\n"
     << "binw = 0.05\nbin(v) = 10**(binw * (floor(log10(v) / binw) + 0.5))\nplot ";
  bool first = true;
  int k = 0;
  for (const Series& s : series) {
    ++k;
    Writer w(dir / "data" / s.file);
    *w << "# " << s.label << " [us]\n";
    for (double v : *s.us) *w << number(v) << '\n';
    w.close();
    if (s.us->empty()) continue;
    const Percentiles p = percentiles(*s.us);
    const std::string title = std::string(s.label) + ": n " + std::to_string(p.n) + ", p50 " +
                              fixed(p.p50, 1) + ", p99 " + fixed(p.p99, 1) + ", max " +
                              fixed(p.max, 1) + " µs";
    gp << (first ? "" : ", \\\n  ") << quoted(std::string("data/") + s.file)
       << " using ($1 > 0 ? bin($1) : 1/0):(1) smooth frequency with histeps lw 2 lt " << k
       << " title " << quoted(title);
    first = false;
  }
  gp << "\n";
}

std::string find_program(const std::string& name) {
  auto runnable = [](const fs::path& p) {
    std::error_code ec;
    return fs::is_regular_file(p, ec) && ::access(p.c_str(), X_OK) == 0;
  };
  if (name.find('/') != std::string::npos) return runnable(name) ? fs::absolute(name).string() : "";
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    const fs::path candidate = fs::path(dir.empty() ? "." : dir) / name;
    if (runnable(candidate)) return fs::absolute(candidate).string();
  }
  return "";
}

}  // namespace

std::vector<std::string> write_plots(const PlotRequest& request) {
  if (!request.recording && !request.latency) throw std::invalid_argument("nothing to plot");
  const fs::path dir = request.out_dir;
  std::error_code ec;
  fs::create_directories(dir / "data", ec);
  if (ec) throw std::runtime_error("cannot create " + (dir / "data").string() + ": " + ec.message());

  std::ostringstream gp;
  std::vector<std::string> pngs;
  gp << "# Drawn by twr-plot";
  if (request.recording) gp << " from " << fs::absolute(request.recording->path).string();
  if (request.latency) gp << (request.recording ? " and " : " from ")
                          << fs::absolute(request.latency_path).string();
  gp << ".\n# Edit and redraw with: cd " << fs::absolute(dir).string() << " && gnuplot "
     << kScriptName << "\n# data/robot_<id>.dat columns: 1 t [s], 2 x [m], 3 y [m], 4 psi [rad], "
     << "5 x_e [m], 6 y_e [m], 7 psi_e [rad], 8 hypot(x_e, y_e) [m]; NaN = none\n"
     << "set encoding utf8\n";
  for (int k = 0; k < static_cast<int>(std::size(kColours)); ++k) {
    gp << "set linetype " << k + 1 << " lc rgb '" << kColours[k] << "' lw 2 pt 7\n";
  }
  gp << "set linetype cycle " << std::size(kColours) << "\n";

  if (const Recording* rec = request.recording) {
    std::vector<Drawn> robots, followers;
    double t0 = std::numeric_limits<double>::infinity(), t1 = -t0;
    for (const RobotTrack& r : rec->robots) {
      write_robot_data(dir, r);
      const int k = r.target < 0 ? 0 : static_cast<int>(followers.size()) + 1;
      robots.push_back({&r, k});
      if (k > 0) followers.push_back({&r, k});
      for (const Sample& s : r.samples) {
        if (std::isfinite(s.t)) t0 = std::min(t0, s.t), t1 = std::max(t1, s.t);
      }
    }
    // Leaders first, so followers are drawn over them.
    std::stable_partition(robots.begin(), robots.end(), [](const Drawn& d) { return d.k == 0; });
    const std::string name = fs::path(rec->path).filename().string();
    const std::string t_range =
        t1 > t0 ? "[" + number(t0) + ":" + number(t1) + "]" : std::string("[*:*]");
    write_paths(gp, robots, name);
    pngs.push_back("paths.png");
    if (!followers.empty()) {
      write_errors(gp, followers, name, t_range);
      write_distance(gp, followers, name, t_range);
      pngs.push_back("errors.png");
      pngs.push_back("distance.png");
    }
  }
  if (request.latency) {
    write_latency(dir, gp, *request.latency, fs::path(request.latency_path).filename().string());
    pngs.push_back("latency.png");
  }
  Writer script(dir / kScriptName);
  *script << gp.str();
  script.close();
  return pngs;
}

void run_gnuplot(const std::string& out_dir, const std::string& gnuplot,
                 const std::string& script_name) {
  const std::string script = (fs::path(out_dir) / script_name).string();
  const std::string exe = find_program(gnuplot);
  if (exe.empty()) {
    throw std::runtime_error(
        "gnuplot not found (looked for '" + gnuplot + "'" +
        (gnuplot.find('/') == std::string::npos ? " in PATH" : "") +
        "); scripts/install-deps installs it (Debian package gnuplot-nox). The script is written: " +
        script);
  }
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error(std::string("fork failed: ") + std::strerror(errno));
  if (pid == 0) {
    if (::chdir(out_dir.c_str()) != 0) ::_exit(126);
    ::execl(exe.c_str(), exe.c_str(), script_name.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw std::runtime_error(std::string("waitpid failed: ") + std::strerror(errno));
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    const std::string how = WIFEXITED(status) ? "exit status " + std::to_string(WEXITSTATUS(status))
                                              : "signal " + std::to_string(WTERMSIG(status));
    throw std::runtime_error(exe + " failed (" + how + ") on " + script);
  }
}

}  // namespace twr::plot
