#include "plot/convoy_score.hpp"

#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

namespace twr::plot {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

int position_of(const std::map<int, const RobotTrack*>& by_id, const RobotTrack& r) {
  int depth = 0;
  const RobotTrack* at = &r;
  while (at->target >= 0 && depth <= static_cast<int>(by_id.size())) {
    const auto it = by_id.find(at->target);
    if (it == by_id.end()) break;
    at = it->second;
    ++depth;
  }
  return depth;
}

FollowerScore score_one(const RobotTrack& own, const RobotTrack& target, const core::Spacing& spacing,
                        double t_from) {
  if (own.samples.size() != target.samples.size()) {
    throw std::invalid_argument("robot " + std::to_string(own.id) + " has " + std::to_string(own.samples.size()) +
                                " rows, its target " + std::to_string(target.id) + " " +
                                std::to_string(target.samples.size()));
  }
  FollowerScore s;
  s.id = own.id;
  s.target = target.id;
  core::PathHistory history(own.samples.size() + 2);
  double sum_sq = 0.0, l2_sum = 0.0;
  std::size_t n = 0;
  for (std::size_t k = 0; k < own.samples.size(); ++k) {
    const Sample& a = own.samples[k];
    const Sample& b = target.samples[k];
    if (a.t != b.t) {
      throw std::invalid_argument("robot " + std::to_string(own.id) + " row " + std::to_string(k) + " is at t = " +
                                  std::to_string(a.t) + ", its target's at t = " + std::to_string(b.t));
    }
    history.push({b.t, {b.x, b.y, b.psi}, {b.u, b.r}});
    const auto ref = history.reference(spacing);
    const core::Posture pose{a.x, a.y, a.psi};
    if (!ref || !core::is_finite(pose)) {
      s.finite = false;
      continue;
    }
    const core::PostureError e = core::body_frame_error(pose, ref->pose);  // eq. (8)
    if (k > 0) l2_sum += e.x_e * e.x_e * (a.t - own.samples[k - 1].t);
    if (a.t + 1e-9 < t_from) continue;
    const double d = std::hypot(e.x_e, e.y_e);
    s.max_error = std::max(s.max_error, d);
    sum_sq += d * d;
    ++n;
  }
  s.rms_error = n ? std::sqrt(sum_sq / static_cast<double>(n)) : kNaN;
  s.spacing_l2 = std::sqrt(l2_sum);
  if (!s.finite) s.max_error = s.rms_error = s.spacing_l2 = kNaN;
  return s;
}

}  // namespace

ConvoyScore score_convoy(const Recording& rec, const core::Spacing& spacing, double t_from) {
  std::map<int, const RobotTrack*> by_id;
  for (const RobotTrack& r : rec.robots) by_id[r.id] = &r;
  ConvoyScore out;
  std::map<int, double> l2;
  for (const RobotTrack& r : rec.robots) {
    if (r.target < 0) continue;
    const auto it = by_id.find(r.target);
    if (it == by_id.end()) {
      throw std::invalid_argument(rec.path + ": robot " + std::to_string(r.id) + " tracks robot " +
                                  std::to_string(r.target) + ", which is not in the recording");
    }
    FollowerScore s = score_one(r, *it->second, spacing, t_from);
    s.position = position_of(by_id, r);
    l2[s.id] = s.spacing_l2;
    out.followers.push_back(s);
  }
  out.max_string_ratio = kNaN;
  for (FollowerScore& s : out.followers) {
    const auto t = l2.find(s.target);
    s.string_ratio = t == l2.end() ? kNaN : s.spacing_l2 / t->second;
    if (std::isfinite(s.string_ratio) && !(out.max_string_ratio >= s.string_ratio)) {
      out.max_string_ratio = s.string_ratio;
    }
    out.worst_max_error = std::max(out.worst_max_error, s.max_error);
    out.worst_rms_error = std::max(out.worst_rms_error, s.rms_error);
    if (!s.finite) out.worst_max_error = out.worst_rms_error = kNaN;
  }
  return out;
}

}  // namespace twr::plot
