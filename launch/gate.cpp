#include "launch/gate.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <stdexcept>

#include "plot/csv.hpp"

namespace twr::launch {

RecordingWatch::RecordingWatch(std::string path, const std::vector<Expectation>& expectations)
    : path_(std::move(path)),
      expectations_(expectations),
      last_t_(std::numeric_limits<double>::quiet_NaN()) {
  for (std::size_t i = 0; i < expectations_.size(); ++i) {
    if (expectations_[i].during) during_.push_back(i);
  }
}

std::optional<GateViolation> RecordingWatch::poll() {
  if (done_ || during_.empty()) return std::nullopt;
  std::ifstream in(path_, std::ios::binary);
  if (!in) return std::nullopt;
  in.seekg(static_cast<std::streamoff>(offset_));
  char buf[1 << 16];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    const std::streamsize n = in.gcount();
    offset_ += static_cast<std::uint64_t>(n);
    partial_.append(buf, static_cast<std::size_t>(n));
    std::size_t start = 0;
    for (std::size_t nl = partial_.find('\n'); nl != std::string::npos;
         nl = partial_.find('\n', start)) {
      const std::string text = partial_.substr(start, nl - start);
      start = nl + 1;
      if (auto v = line(text)) {
        done_ = true;
        return v;
      }
    }
    partial_.erase(0, start);
  }
  return std::nullopt;
}

std::optional<GateViolation> RecordingWatch::line(const std::string& text) {
  if (!header_) {
    header_ = true;
    if (text.rfind("t,robot,target,x,y", 0) != 0) {
      throw std::runtime_error(path_ + ":1: not a world recording (header '" + text + "')");
    }
    return std::nullopt;
  }
  if (text.empty() || text == "\r") return std::nullopt;
  const auto f = plot::split_fields(text);
  if (f.size() < 5) return std::nullopt;
  const double t = plot::number_field(f[0], "t", path_, 0);
  const int id = static_cast<int>(plot::integer_field(f[1], "robot", path_, 0, -1));
  std::optional<GateViolation> v;
  if (have_step_ && t != step_t_) {
    v = check_step();  // every robot of the previous step is in
    step_.clear();
  }
  have_step_ = true;
  step_t_ = t;
  target_[id] = static_cast<int>(plot::integer_field(f[2], "target", path_, 0, -1));
  step_[id] = {plot::number_field(f[3], "x", path_, 0), plot::number_field(f[4], "y", path_, 0)};
  return v;
}

std::optional<GateViolation> RecordingWatch::check_step() {
  last_t_ = step_t_;
  for (const std::size_t i : during_) {
    const Expectation& e = expectations_[i];
    // closest_approach_m, the one during-run key: each selected robot's nearest other.
    for (const auto& [id, p] : step_) {
      const bool selected =
          e.robots.kind == RobotSelection::Kind::kList
              ? std::find(e.robots.ids.begin(), e.robots.ids.end(), id) != e.robots.ids.end()
              : e.robots.kind != RobotSelection::Kind::kFollowers || target_[id] >= 0;
      if (!selected) continue;
      for (const auto& [other, q] : step_) {
        if (other == id) continue;
        const double d = std::hypot(p.x - q.x, p.y - q.y);
        if (d < e.limit) return GateViolation{i, step_t_, id, other, d};
      }
    }
  }
  return std::nullopt;
}

}  // namespace twr::launch
