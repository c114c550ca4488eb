#include "guard/message_check.hpp"

#include <cmath>
#include <cstdio>

namespace twr::guard {
namespace {

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

}  // namespace

std::string roster_fault(const twr::Roster& r) {
  if (!std::isfinite(r.dt()) || r.dt() <= 0.0)
    return "dt must be finite and > 0 (got " + num(r.dt()) + ")";
  if (!(r.max_wheel_speed() > 0.0)) {
    return "max_wheel_speed must be > 0 (got " + num(r.max_wheel_speed()) + ")";
  }
  if (!std::isfinite(r.track_width()) || r.track_width() <= 0.0) {
    return "track_width must be finite and > 0 (got " + num(r.track_width()) + ")";
  }
  for (const twr::RosterEntry& e : r.robots()) {
    if (e.target() < -1) {
      return "robot " + std::to_string(e.id()) + ": target must be -1 or an id (got " +
             std::to_string(e.target()) + ")";
    }
  }
  return "";
}

std::string status_fault(const twr::TrackerStatus& s, std::uint32_t topic_id) {
  if (s.id() != topic_id) {
    return "id " + std::to_string(s.id()) + " on robot " + std::to_string(topic_id) + "'s topic";
  }
  if (s.target() < -1) return "target must be -1 or an id (got " + std::to_string(s.target()) + ")";
  for (double v : {s.loop_mean_us(), s.loop_max_us(), s.hop_p50_us(), s.hop_p99_us(),
                   s.hop_max_us(), s.jitter_us(), s.jitter_p99_p50_us(), s.spacing_l2()}) {
    if (!std::isfinite(v)) return "a non-finite figure (" + num(v) + ")";
  }
  return "";
}

std::string printable(std::string_view text) {
  std::string out(text);
  for (char& c : out) {
    const auto b = static_cast<unsigned char>(c);
    if (b < 0x20 || b > 0x7e) c = '?';
  }
  return out;
}

namespace {

template <class BoundedString>
void clean(BoundedString& s) {
  const std::string text = s.to_string();
  const std::string clean_text = printable(text);
  if (clean_text != text) s = clean_text;
}

}  // namespace

void make_printable(twr::Roster& r) { clean(r.detail()); }

void make_printable(twr::TrackerStatus& s) {
  clean(s.controller());
  clean(s.detail());
  clean(s.state_drops().last_detail());
}

void make_printable(twr::WorldStatus& w) { clean(w.cmd_drops().last_detail()); }

}  // namespace twr::guard
