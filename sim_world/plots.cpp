#include "sim_world/plots.hpp"

#include <fstream>
#include <stdexcept>

#include "plot/figures.hpp"

namespace twr::sim {
namespace {

// Rows of a recording come step by step, robots in order (here B = 0, A = 1), so
// 'every 2::robot' after the header picks one robot's rows. Filtering with an undefined
// value instead (1/0) would break every line at the other robot's rows.
std::string only_robot(int robot, int x, int y) {
  return "skip 1 every 2::" + std::to_string(robot) + " using " + std::to_string(x) + ":" +
         std::to_string(y);
}

void write_paths(std::ofstream& gp, const FigureSpec& f) {
  gp << "reset\nset datafile separator ','\n"
     << "set terminal pngcairo size 900,800 font ',11'\nset output '" << f.png << "'\n"
     << "set title '" << f.title << "'\nset xlabel 'x [m]'\nset ylabel 'y [m]'\n"
     << "set size ratio -1\nset key outside right\nset grid\nplot \\\n";
  gp << "  'paper_" << f.runs.front() << ".csv' " << only_robot(0, 4, 5)
     << " with lines lw 3 lc rgb 'black' title 'B (reference)'";
  for (const std::string& run : f.runs) {
    gp << ", \\\n  'paper_" << run << ".csv' " << only_robot(1, 4, 5)
       << " with lines lw 2 title 'A, " << run << "'";
  }
  gp << "\n";
}

void write_errors(std::ofstream& gp, const FigureSpec& f) {
  gp << "reset\nset datafile separator ','\n"
     << "set terminal pngcairo size 900,1000 font ',11'\nset output '" << f.png << "'\n"
     << "set multiplot layout 3,1 title '" << f.title << "'\nset grid\nset key right\n"
     << "set lmargin 12\nset rmargin 14\nset xrange [0:*]\n";
  const char* names[] = {"x_e [m]", "y_e [m]", "{/Symbol y}_e [rad]"};
  for (int c = 0; c < 3; ++c) {
    gp << "set ylabel '" << names[c] << "'\n"
       << (c == 2 ? "set xlabel 't [s]'\n" : "unset xlabel\n") << "plot ";
    for (std::size_t i = 0; i < f.runs.size(); ++i) {
      gp << (i ? ", \\\n  " : "") << "'paper_" << f.runs[i] << ".csv' " << only_robot(1, 1, 9 + c)
         << " with lines lw 2 title '" << f.runs[i] << "'";
    }
    gp << "\n";
  }
  gp << "unset multiplot\n";
}

}  // namespace

void draw_figures(const std::string& dir, const std::vector<FigureSpec>& figures) {
  const std::string script = dir + "/figures.gp";
  {
    std::ofstream gp(script);
    if (!gp) throw std::runtime_error("cannot write " + script);
    // The directory goes into a comment only when it cannot end the comment line.
    gp << "# Drawn by twr-paper; rerun with: cd "
       << (dir.find_first_of("\r\n") == std::string::npos ? dir : "<this directory>")
       << " && gnuplot figures.gp\n";
    for (const FigureSpec& f : figures) {
      if (f.paths) {
        write_paths(gp, f);
      } else {
        write_errors(gp, f);
      }
    }
  }
  plot::run_gnuplot(dir, "gnuplot", "figures.gp");  // no shell: `dir` may hold any character
}

}  // namespace twr::sim
