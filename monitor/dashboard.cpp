#include "monitor/dashboard.hpp"

#include <ncurses.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace twr::monitor {
namespace {

constexpr double kPi = 3.14159265358979323846;

// One table column: how wide, and how to print a robot's cell.
struct Column {
  const char* title;
  int width;
  std::string (*cell)(const RobotView&, std::int64_t now_ns);
};

std::string fmt(const char* f, double v) {
  if (!std::isfinite(v)) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

double err_dist(const RobotView& v) {
  return v.cmd && v.cmd->has_error() ? std::hypot(v.cmd->x_e(), v.cmd->y_e()) : NAN;
}

double state_field(const RobotView& v, double (twr::RobotState::*get)() const) {
  return v.state ? ((*v.state).*get)() : NAN;
}

double err_field(const RobotView& v, double (twr::VelocityCommand::*get)() const) {
  return v.cmd && v.cmd->has_error() ? ((*v.cmd).*get)() : NAN;
}

std::string lat(const LatencySummary& h) {
  if (h.n == 0) return "-";
  return fmt("%.0f", h.p50) + "/" + fmt("%.0f", h.p99);
}

// In priority order: the first ones fit in 80 columns.
const Column kColumns[] = {
    {"id", 4, [](const RobotView& v, std::int64_t) { return std::to_string(v.id); }},
    {"role", 5, [](const RobotView& v, std::int64_t) { return std::string(v.leader ? "lead" : "foll"); }},
    {"tgt", 4, [](const RobotView& v, std::int64_t) { return v.leader ? std::string("-") : std::to_string(v.target); }},
    {"x", 8, [](const RobotView& v, std::int64_t) { return fmt("%.2f", state_field(v, &twr::RobotState::x)); }},
    {"y", 8, [](const RobotView& v, std::int64_t) { return fmt("%.2f", state_field(v, &twr::RobotState::y)); }},
    {"psi", 6, [](const RobotView& v, std::int64_t) { return fmt("%.2f", state_field(v, &twr::RobotState::psi)); }},
    {"u", 6, [](const RobotView& v, std::int64_t) { return fmt("%.2f", state_field(v, &twr::RobotState::u)); }},
    {"r", 6, [](const RobotView& v, std::int64_t) { return fmt("%.2f", state_field(v, &twr::RobotState::r)); }},
    {"|e|", 7, [](const RobotView& v, std::int64_t) { return fmt("%.3f", err_dist(v)); }},
    {"gap", 6, [](const RobotView& v, std::int64_t) { return fmt("%.2f", v.gap_m); }},
    {"Hz", 5, [](const RobotView& v, std::int64_t) { return fmt("%.0f", v.state_rate_hz); }},
    {"late", 6, [](const RobotView& v, std::int64_t) { return v.link ? std::to_string(v.link->late_steps()) : std::string("-"); }},
    {"health", 8, [](const RobotView& v, std::int64_t) { return std::string(health_name(v.health)); }},
    // ||e_i||_2 / ||e_(i-1)||_2 of the spacing error: above 1 it grows down the chain.
    {"L2 rat", 7, [](const RobotView& v, std::int64_t) { return fmt("%.2f", v.string_ratio); }},
    // Steps the safety filter capped the follower's speed; "*" while it does.
    {"safe", 7, [](const RobotView& v, std::int64_t) {
       if (!v.status || v.leader) return std::string("-");
       return std::to_string(v.status->safety_binds()) + (v.status->safety_bound() ? "*" : ""); }},
    // Samples dropped by the checks: states at the robot / its commands at the world.
    {"drop s/c", 9, [](const RobotView& v, std::int64_t) {
       return (v.status ? std::to_string(v.status->state_drops().total()) : std::string("-")) + "/" +
              (v.link ? std::to_string(v.link->cmd_drops()) : std::string("-")); }},
    {"x_e", 7, [](const RobotView& v, std::int64_t) { return fmt("%.3f", err_field(v, &twr::VelocityCommand::x_e)); }},
    {"y_e", 7, [](const RobotView& v, std::int64_t) { return fmt("%.3f", err_field(v, &twr::VelocityCommand::y_e)); }},
    {"psi_e", 7, [](const RobotView& v, std::int64_t) { return fmt("%.3f", err_field(v, &twr::VelocityCommand::psi_e)); }},
    // Measured by the robot where its tracker runs (from its status).
    {"hop us", 10, [](const RobotView& v, std::int64_t) {
       return v.status ? fmt("%.0f", v.status->hop_p50_us()) + "/" + fmt("%.0f", v.status->hop_p99_us()) : std::string("-"); }},
    {"jit us", 7, [](const RobotView& v, std::int64_t) {
       return v.status ? fmt("%.0f", v.status->jitter_us()) : std::string("-"); }},
    // Measured by the monitor: the state's stamp -> the answering command here.
    {"loop us", 10, [](const RobotView& v, std::int64_t) { return lat(v.loop); }},
    {"cmd age", 8, [](const RobotView& v, std::int64_t now) {
       return v.cmd ? fmt("%.0fms", static_cast<double>(now - v.cmd_recv_ns) * 1e-6) : std::string("-"); }},
    {"in age", 7, [](const RobotView& v, std::int64_t) {
       return v.status && !v.leader ? fmt("%.0fms", v.status->input_age_ms()) : std::string("-"); }},
    {"ctrl loop us", 13, [](const RobotView& v, std::int64_t) {
       return v.status ? fmt("%.1f", v.status->loop_mean_us()) + "/" + fmt("%.0f", v.status->loop_max_us()) : std::string("-"); }},
};

void put(int y, int x, const std::string& text, int width) {
  if (width <= 0) return;
  mvaddnstr(y, x, text.c_str(), width);
}

}  // namespace

Dashboard::Dashboard(int domain, bool ascii) : domain_(domain), ascii_(ascii) {
  initscr();
  cbreak();
  noecho();
  keypad(stdscr, TRUE);
  curs_set(0);
  if (has_colors()) {
    start_color();
    use_default_colors();
    init_pair(1, COLOR_GREEN, -1);
    init_pair(2, COLOR_YELLOW, -1);
    init_pair(3, COLOR_RED, -1);
    init_pair(4, COLOR_CYAN, -1);
    colour_ = true;
  }
}

Dashboard::~Dashboard() { endwin(); }

bool Dashboard::handle_keys(int wait_ms) {
  timeout(wait_ms);
  for (int ch = getch(); ch != ERR; ch = getch()) {
    timeout(0);
    switch (ch) {
      case 'q': case 'Q': return false;
      case 'p': case 'P': paused_ = !paused_; break;
      case 'h': case 'H': case '?': help_ = !help_; break;
      case '\n': case KEY_ENTER: case 'd': detail_ = !detail_; break;
      case KEY_DOWN: case '\t': case 'j':
        if (robot_count_) selected_ = (selected_ + 1) % robot_count_;
        break;
      case KEY_UP: case KEY_BTAB: case 'k':
        if (robot_count_) selected_ = (selected_ + robot_count_ - 1) % robot_count_;
        break;
      case 27: detail_ = help_ = false; break;
      default: break;  // KEY_RESIZE included: the next draw uses the new size
    }
  }
  return true;
}

void Dashboard::set_health_colour(Health h, bool on) {
  int attr = 0;
  if (colour_) {
    const int pair = h == Health::kOk ? 1 : h == Health::kStale ? 2 : h == Health::kLost ? 3 : 4;
    attr = COLOR_PAIR(pair);
  } else if (h != Health::kOk) {
    attr = A_BOLD | (h == Health::kLost ? A_REVERSE : 0);
  }
  if (on) attron(attr); else attroff(attr);
}

void Dashboard::draw(const Snapshot& s) {
  erase();
  int height = 0, width = 0;
  getmaxyx(stdscr, height, width);
  robot_count_ = s.robots.size();
  if (robot_count_ && selected_ >= robot_count_) selected_ = robot_count_ - 1;
  if (height < 8 || width < 40) {
    put(0, 0, "twr-monitor: terminal too small (need 40x8)", width);
    refresh();
    return;
  }
  draw_header(s, width);
  if (help_) {
    draw_help(height, width);
    refresh();
    return;
  }
  const int table_rows = std::min<int>(static_cast<int>(s.robots.size()) + 1, std::max(3, (height - 2) / 2));
  const int table_end = draw_table(s, 1, table_rows, width);
  const int rest = height - table_end - 1;
  if (detail_ && !s.robots.empty()) {
    draw_detail(s, table_end, rest, width);
  } else {
    const int map_w = width >= 100 ? width * 2 / 3 : width * 3 / 5;
    draw_map(s, table_end, 0, rest, map_w);
    draw_alerts(s, table_end, map_w + 1, rest, width - map_w - 1);
  }
  attron(A_DIM);
  put(height - 1, 0, "q quit  p pause  up/down/tab select  enter detail  h help", width);
  attroff(A_DIM);
  refresh();
}

void Dashboard::draw_header(const Snapshot& s, int width) {
  std::string h = "twr-monitor  domain " + std::to_string(domain_);
  if (!s.roster) {
    h += "  waiting for the roster (is twr-sim running on this domain?)";
  } else {
    const char* state[] = {"starting", "running", "finished", "ABORTED"};
    const int st = static_cast<int>(s.roster->state());
    h += std::string("  ") + (s.roster->lockstep() ? "lockstep" : "real time") + "  " +
         (st >= 0 && st < 4 ? state[st] : "?") + "  " + std::to_string(s.robots.size()) + " robots";
  }
  if (s.world && s.world->rate_hz() > 0.0) {  // real time
    h += "  t " + fmt("%.1f", s.world->sim_time()) + " s  late " +
         std::to_string(s.world->late_steps()) + "  overruns " + std::to_string(s.world->overruns()) +
         "  loop p50/p99 " + fmt("%.0f", s.world->loop_p50_us()) + "/" +
         fmt("%.0f", s.world->loop_p99_us()) + " us";
  } else if (s.world) {  // lockstep: the world status carries the step and the drops only
    h += "  t " + fmt("%.2f", s.world->sim_time()) + " s";
  } else if (!s.robots.empty() && s.robots.front().state) {
    h += "  t " + fmt("%.2f", s.robots.front().state->sim_time()) + " s";
  }
  if (s.world && s.world->cmd_drops().total() > 0) {
    h += "  commands dropped " + std::to_string(s.world->cmd_drops().total());
  }
  if (paused_) h += "  [PAUSED]";
  attron(A_BOLD);
  put(0, 0, h, width);
  attroff(A_BOLD);
}

int Dashboard::draw_table(const Snapshot& s, int top, int height, int width) {
  // Columns that fit, in priority order.
  std::vector<const Column*> cols;
  int used = 0;
  for (const Column& c : kColumns) {
    if (used + c.width > width) break;
    cols.push_back(&c);
    used += c.width;
  }
  attron(A_UNDERLINE);
  int x = 0;
  for (const Column* c : cols) {
    put(top, x, c->title, c->width - 1);
    x += c->width;
  }
  attroff(A_UNDERLINE);
  const int rows = height - 1;
  if (selected_ < scroll_) scroll_ = selected_;
  if (rows > 0 && selected_ >= scroll_ + static_cast<std::size_t>(rows)) scroll_ = selected_ - rows + 1;
  for (int r = 0; r < rows && scroll_ + r < s.robots.size(); ++r) {
    const std::size_t i = scroll_ + r;
    const RobotView& v = s.robots[i];
    if (i == selected_) attron(A_REVERSE);
    x = 0;
    for (const Column* c : cols) {
      const bool health = std::string(c->title) == "health";
      if (health) set_health_colour(v.health, true);
      put(top + 1 + r, x, c->cell(v, s.now_ns), c->width - 1);
      if (health) set_health_colour(v.health, false);
      x += c->width;
    }
    if (i == selected_) attroff(A_REVERSE);
  }
  if (s.robots.size() > static_cast<std::size_t>(rows) && rows > 0) {
    put(top, width - 12, "[" + std::to_string(scroll_ + 1) + "-" +
                             std::to_string(std::min(s.robots.size(), scroll_ + rows)) + "/" +
                             std::to_string(s.robots.size()) + "]", 12);
  }
  return top + height;
}

void Dashboard::draw_map(const Snapshot& s, int top, int left, int height, int width) {
  if (height < 3 || width < 10) return;
  attron(A_BOLD);
  put(top, left, "map", width);
  attroff(A_BOLD);
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  for (const RobotView& v : s.robots) {
    for (const TrailPoint& p : v.trail) {
      x0 = std::min(x0, p.x); x1 = std::max(x1, p.x); y0 = std::min(y0, p.y); y1 = std::max(y1, p.y);
    }
    if (v.state) {
      x0 = std::min(x0, v.state->x()); x1 = std::max(x1, v.state->x());
      y0 = std::min(y0, v.state->y()); y1 = std::max(y1, v.state->y());
    }
  }
  if (!std::isfinite(x0)) return;
  const int rows = height - 1, cols = width;
  // Characters are about twice as tall as wide: one row spans two columns' worth of metres.
  const double span = std::max({(x1 - x0) / cols, (y1 - y0) * 2.0 / rows, 1e-3}) * 1.05;
  const double cx = 0.5 * (x0 + x1), cy = 0.5 * (y0 + y1);
  auto cell = [&](double x, double y, int& r, int& c) {
    c = static_cast<int>(std::floor((x - cx) / span + cols / 2.0));
    r = static_cast<int>(std::floor(-(y - cy) / (2.0 * span) + rows / 2.0));
    return r >= 0 && r < rows && c >= 0 && c < cols;
  };
  int r = 0, c = 0;
  for (const RobotView& v : s.robots) {
    for (const TrailPoint& p : v.trail) {
      if (cell(p.x, p.y, r, c)) mvaddch(top + 1 + r, left + c, '.');
    }
  }
  static const char* kUnicode[] = {"→", "↗", "↑", "↖", "←", "↙", "↓", "↘"};
  static const char kAscii[] = {'>', '/', '^', '\\', '<', '/', 'v', '\\'};
  for (std::size_t i = 0; i < s.robots.size(); ++i) {
    const RobotView& v = s.robots[i];
    if (!v.state || !cell(v.state->x(), v.state->y(), r, c)) continue;
    const int octant = static_cast<int>(std::lround(v.state->psi() / (kPi / 4.0))) & 7;
    set_health_colour(v.health, true);
    if (i == selected_) attron(A_REVERSE);
    if (ascii_) {
      mvaddch(top + 1 + r, left + c, static_cast<chtype>(kAscii[octant]));
    } else {
      mvaddstr(top + 1 + r, left + c, kUnicode[octant]);
    }
    if (i == selected_) attroff(A_REVERSE);
    set_health_colour(v.health, false);
    if (c + 1 < cols) put(top + 1 + r, left + c + 1, std::to_string(v.id), cols - c - 1);
  }
  attron(A_DIM);
  put(top, left + 4, " " + fmt("%.2f", span) + " m/col", width - 4);
  attroff(A_DIM);
}

void Dashboard::draw_alerts(const Snapshot& s, int top, int left, int height, int width) {
  if (height < 2 || width < 10) return;
  attron(A_BOLD);
  put(top, left, "alerts", width);
  attroff(A_BOLD);
  const int rows = height - 1;
  const int n = static_cast<int>(s.alerts.size());
  for (int i = 0; i < rows && i < n; ++i) {
    const Alert& a = s.alerts[n - 1 - i];  // newest first
    const double ago = static_cast<double>(s.now_ns - a.at_ns) * 1e-9;
    put(top + 1 + i, left, fmt("%4.0fs ", ago) + a.text, width);
  }
}

void Dashboard::draw_detail(const Snapshot& s, int top, int height, int width) {
  const RobotView& v = s.robots[selected_];
  attron(A_BOLD);
  put(top, 0, "robot " + std::to_string(v.id) + (v.leader ? " (leader)" : " (follows " + std::to_string(v.target) + ")") +
                  (v.status ? "  controller " + v.status->controller().to_string() : ""), width);
  attroff(A_BOLD);
  std::vector<std::string> lines;
  lines.push_back("states " + std::to_string(v.states) + " at " + fmt("%.1f", v.state_rate_hz) +
                  " Hz   commands " + std::to_string(v.commands) + "   bad samples " +
                  std::to_string(v.bad_samples));
  if (v.status) {
    lines.push_back("at the robot: state hop p50/p99/max " + fmt("%.0f", v.status->hop_p50_us()) + "/" +
                    fmt("%.0f", v.status->hop_p99_us()) + "/" + fmt("%.0f", v.status->hop_max_us()) +
                    " us, jitter " + fmt("%.0f", v.status->jitter_us()) + " us (p99-p50 " +
                    fmt("%.0f", v.status->jitter_p99_p50_us()) + " us)");
  }
  lines.push_back("at the monitor: state hop p50/p99/max " + lat(v.state_hop) + "/" + fmt("%.0f", v.state_hop.max) +
                  " us   loop " + lat(v.loop) + "/" + fmt("%.0f", v.loop.max) + " us");
  lines.push_back("period jitter: std dev " + fmt("%.0f", v.interarrival.stddev) + " us, p99-p50 " +
                  fmt("%.0f", v.interarrival.p99 - v.interarrival.p50) + " us");
  lines.push_back("error now " + fmt("%.4f", err_dist(v)) + " m   max " + fmt("%.4f", v.max_error_m) +
                  " m   gap " + fmt("%.3f", v.gap_m) + " m");
  if (v.status && !v.leader) {
    lines.push_back("spacing error L2 " + fmt("%.4f", v.status->spacing_l2()) + " m s^0.5, ratio to its target's " +
                    fmt("%.2f", v.string_ratio) + "   inputs: age " + fmt("%.1f", v.status->input_age_ms()) +
                    " ms, dropped " + std::to_string(v.status->inputs_dropped()) + ", held steps " +
                    std::to_string(v.status->held_steps()));
  }
  if (v.status) {
    const twr::SampleDrops& d = v.status->state_drops();
    std::string l = "states dropped at the robot " + std::to_string(d.total());
    for (std::size_t i = 0; i < guard::kReasons; ++i) {
      if (d.by_reason()[i] > 0) l += std::string("  ") + kDropKeys[i] + " " + std::to_string(d.by_reason()[i]);
    }
    if (d.total() > 0) l += "  last: " + d.last_detail().to_string();
    lines.push_back(l);
    if (v.status->health() == twr::WAITING) lines.push_back("robot: " + v.status->detail().to_string());
  }
  if (v.link) lines.push_back("world: commands dropped " + std::to_string(v.link->cmd_drops()));
  if (v.link) {
    lines.push_back("world: late steps " + std::to_string(v.link->late_steps()) + (v.link->braking() ? "  BRAKING" : "") +
                    "   command age " + fmt("%.1f", v.link->cmd_age_ms()) + " ms");
  }
  int y = top + 1;
  for (const std::string& l : lines) {
    if (y >= top + height) return;
    put(y++, 2, l, width - 2);
  }
  if (y + 1 >= top + height || v.error_history.empty()) return;
  // Sparkline of the distance to the reference, newest right.
  static const char* kBlocks[] = {"▁", "▂", "▃", "▄", "▅", "▆", "▇", "█"};
  static const char kAsciiBlocks[] = " .:-=+*#";
  const int n = std::min<int>(static_cast<int>(v.error_history.size()), width - 4);
  double top_value = 1e-9;
  for (int i = 0; i < n; ++i) top_value = std::max(top_value, v.error_history[v.error_history.size() - n + i]);
  put(y++, 2, "error history (0.1 s per mark, top " + fmt("%.3f", top_value) + " m):", width - 2);
  move(y, 2);
  for (int i = 0; i < n; ++i) {
    const double e = v.error_history[v.error_history.size() - n + i];
    const int level = std::clamp(static_cast<int>(e / top_value * 7.999), 0, 7);
    if (ascii_) {
      addch(static_cast<chtype>(kAsciiBlocks[level]));
    } else {
      addstr(kBlocks[level]);
    }
  }
}

void Dashboard::draw_help(int height, int width) {
  const char* lines[] = {
      "twr-monitor keys",
      "  q        quit (the terminal is restored)",
      "  p        pause / resume the display (data keeps arriving)",
      "  up/down, tab, j/k   select a robot",
      "  enter, d  detail view of the selected robot (error sparkline)",
      "  h, ?     this help; esc closes it",
      "",
      "columns: role lead/foll; tgt = target; |e| = distance to its reference [m];",
      "gap = distance to its target [m]; Hz = state rate; late = late steps (world);",
      "hop = the robot's own state hop, world write -> its tracker, p50/p99 [us];",
      "jit = std dev of its state inter-arrival [us] (both from its status);",
      "loop = state stamp -> the monitor has the answering command, p50/p99 [us];",
      "drop s/c = samples dropped by the checks: states at the robot / its commands",
      "at the world (NaN, beyond limits, wrong id, seq repeated or back, future stamp);",
      "health: OK, STALE (no state for 3 periods or command older than 0.5 s),",
      "LOST (no state for 2 s), STOPPED (braking, or the run has ended).",
  };
  int y = 2;
  for (const char* l : lines) {
    if (y >= height - 1) break;
    put(y++, 2, l, width - 2);
  }
}

}  // namespace twr::monitor
