#pragma once
// The full-screen console dashboard (ncurses): a header, a table row per robot, a
// top-down map with heading glyphs and trails, an alerts pane, a detail view of the
// selected robot with its error history as a sparkline, and a help screen.
// Works in 80x24 and uses more room when there is more; with or without colour.

#include <cstdint>
#include <string>

#include "monitor/model.hpp"

namespace twr::monitor {

class Dashboard {
 public:
  /// Takes over the terminal (initscr); the destructor gives it back (endwin).
  Dashboard(int domain, bool ascii);
  ~Dashboard();
  Dashboard(const Dashboard&) = delete;
  Dashboard& operator=(const Dashboard&) = delete;

  /// Reads the keys pressed since the last call (waits up to `wait_ms` for the first).
  /// Returns false when the user asked to quit.
  bool handle_keys(int wait_ms);
  bool paused() const { return paused_; }
  void draw(const Snapshot& s);

 private:
  void draw_header(const Snapshot& s, int width);
  int draw_table(const Snapshot& s, int top, int height, int width);
  void draw_map(const Snapshot& s, int top, int left, int height, int width);
  void draw_alerts(const Snapshot& s, int top, int left, int height, int width);
  void draw_detail(const Snapshot& s, int top, int height, int width);
  void draw_help(int height, int width);
  void set_health_colour(Health h, bool on);

  int domain_;
  bool ascii_;
  bool colour_ = false;
  bool paused_ = false, help_ = false, detail_ = false;
  std::size_t selected_ = 0, scroll_ = 0, robot_count_ = 0;
};

}  // namespace twr::monitor
