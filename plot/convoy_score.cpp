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

FollowerScore score_one(const RobotTrack& own, const RobotTrack& target,
                        const core::Spacing& spacing, double t_from,
                        const core::DriveLimits& drive) {
  FollowerScore s;
  s.id = own.id;
  s.target = target.id;
  const std::vector<core::PostureError> errors = true_errors(own, target, spacing, drive);
  double sum_sq = 0.0, l2_sum = 0.0;
  std::size_t n = 0;
  for (std::size_t k = 0; k < own.samples.size(); ++k) {
    const Sample& a = own.samples[k];
    const core::PostureError& e = errors[k];
    if (std::isnan(e.x_e)) {
      s.finite = false;
      continue;
    }
    if (k > 0) l2_sum += e.x_e * e.x_e * (a.t - own.samples[k - 1].t);
    s.peak_x_e = std::max(s.peak_x_e, std::abs(e.x_e));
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

std::vector<core::PostureError> true_errors(const RobotTrack& own, const RobotTrack& target,
                                            const core::Spacing& spacing, core::DriveLimits drive) {
  // The target's samples up to each own sample's time go to the reference first. In the
  // world's recording both have a row at every step (each own row meets the target's row
  // of its own step); a recording of received samples (MCAP, best effort) may miss some.
  core::SpacingReference reference(spacing, drive, target.samples.size() + 2);
  std::vector<core::PostureError> out(own.samples.size(), core::PostureError{kNaN, kNaN, kNaN});
  std::size_t j = 0;
  for (std::size_t k = 0; k < own.samples.size(); ++k) {
    const Sample& a = own.samples[k];
    for (; j < target.samples.size() && target.samples[j].t <= a.t; ++j) {
      const Sample& b = target.samples[j];
      reference.observe({b.t, {b.x, b.y, b.psi}, {b.u, b.r}});
    }
    if (j == 0) continue;  // nothing of the target yet
    const core::Posture pose{a.x, a.y, a.psi};
    const auto ref = reference.at(pose);
    if (!ref || !core::is_finite(pose)) continue;
    out[k] = core::body_frame_error(pose, ref->pose);  // eq. (8)
  }
  return out;
}

double closest_approach(const Recording& rec) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < rec.robots.size(); ++i) {
    for (std::size_t j = i + 1; j < rec.robots.size(); ++j) {
      const auto& a = rec.robots[i].samples;
      const auto& b = rec.robots[j].samples;
      for (std::size_t k = 0; k < std::min(a.size(), b.size()); ++k) {
        best = std::min(best, std::hypot(a[k].x - b[k].x, a[k].y - b[k].y));
      }
    }
  }
  return best;
}

ConvoyScore score_convoy(const Recording& rec, const core::Spacing& spacing, double t_from,
                         core::DriveLimits drive) {
  return score_convoy(
      rec, [&spacing](int) { return spacing; }, t_from, drive);
}

ConvoyScore score_convoy(const Recording& rec, const std::function<core::Spacing(int)>& spacing_of,
                         double t_from, core::DriveLimits drive) {
  std::map<int, const RobotTrack*> by_id;
  for (const RobotTrack& r : rec.robots) by_id[r.id] = &r;
  ConvoyScore out;
  std::map<int, double> l2, peak;
  for (const RobotTrack& r : rec.robots) {
    if (r.target < 0) continue;
    const auto it = by_id.find(r.target);
    if (it == by_id.end()) {
      throw std::invalid_argument(rec.path + ": robot " + std::to_string(r.id) + " tracks robot " +
                                  std::to_string(r.target) + ", which is not in the recording");
    }
    FollowerScore s = score_one(r, *it->second, spacing_of(r.id), t_from, drive);
    s.position = position_of(by_id, r);
    l2[s.id] = s.spacing_l2;
    peak[s.id] = s.peak_x_e;
    out.followers.push_back(s);
  }
  out.max_string_ratio = out.max_peak_ratio = kNaN;
  for (FollowerScore& s : out.followers) {
    const auto t = l2.find(s.target);
    s.string_ratio = t == l2.end() ? kNaN : s.spacing_l2 / t->second;
    s.peak_ratio = t == l2.end() ? kNaN : s.peak_x_e / peak[s.target];
    if (std::isfinite(s.string_ratio) && !(out.max_string_ratio >= s.string_ratio)) {
      out.max_string_ratio = s.string_ratio;
    }
    if (std::isfinite(s.peak_ratio) && !(out.max_peak_ratio >= s.peak_ratio))
      out.max_peak_ratio = s.peak_ratio;
    out.worst_max_error = std::max(out.worst_max_error, s.max_error);
    out.worst_rms_error = std::max(out.worst_rms_error, s.rms_error);
    if (!s.finite) out.worst_max_error = out.worst_rms_error = kNaN;
  }
  return out;
}

}  // namespace twr::plot
