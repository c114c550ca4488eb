#include "core/spacing.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace twr::core {
namespace {

Posture lerp(const Posture& a, const Posture& b, double w) {
  // Heading along the short way round, so that the seam at +-pi does not flip it.
  return {a.x + w * (b.x - a.x), a.y + w * (b.y - a.y), wrap_angle(a.psi + w * wrap_angle(b.psi - a.psi))};
}

Velocity lerp(const Velocity& a, const Velocity& b, double w) {
  return {a.u + w * (b.u - a.u), a.r + w * (b.r - a.r)};
}

// At rest: the wheels did nothing over the step (the pose may still differ by noise).
bool resting(const TargetSample& a) { return a.velocity.u == 0.0 && a.velocity.r == 0.0; }

}  // namespace

SpacingPolicy parse_spacing_policy(std::string_view name) {
  if (name == "auto") return SpacingPolicy::kAuto;
  if (name == "headway") return SpacingPolicy::kHeadway;
  if (name == "path-delay") return SpacingPolicy::kPathDelay;
  throw std::invalid_argument("spacing policy must be auto, headway or path-delay (got \"" + std::string(name) +
                              "\")");
}

std::string_view to_string(SpacingPolicy policy) {
  switch (policy) {
    case SpacingPolicy::kAuto:
      return "auto";
    case SpacingPolicy::kHeadway:
      return "headway";
    case SpacingPolicy::kPathDelay:
      return "path-delay";
  }
  return "?";
}

SpacingPolicy Spacing::resolved() const noexcept {
  if (policy != SpacingPolicy::kAuto) return policy;
  return gap_s > 0.0 && std::isfinite(gap_s) ? SpacingPolicy::kHeadway : SpacingPolicy::kPathDelay;
}

bool Spacing::onto_target() const noexcept {
  return resolved() == SpacingPolicy::kPathDelay && gap_s == 0.0 && d0 == 0.0;
}

void Spacing::validate() const {
  std::ostringstream msg;
  if (std::isnan(gap_s) || gap_s < 0.0) {
    msg << "gap_s must be >= 0 (got " << gap_s << ")";
  } else if (!std::isfinite(d0) || d0 < 0.0) {
    msg << "d0 must be finite and >= 0 (got " << d0 << ")";
  } else if (resolved() == SpacingPolicy::kHeadway && !(gap_s > 0.0 && std::isfinite(gap_s))) {
    msg << "gap_s must be finite and > 0 for the headway policy (got " << gap_s << ")";
  } else {
    return;
  }
  throw std::invalid_argument(msg.str());
}

PathHistory::PathHistory(std::size_t capacity) {
  if (capacity < 2) {
    throw std::invalid_argument("history capacity must be >= 2 (got " + std::to_string(capacity) +
                                ")");
  }
  ring_.resize(capacity);
}

double PathHistory::travelled() const noexcept { return size_ == 0 ? 0.0 : at(size_ - 1).s; }

bool PathHistory::push(const TargetSample& sample) noexcept {
  if (!std::isfinite(sample.t) || !is_finite(sample.pose) || !is_finite(sample.velocity)) {
    return false;
  }
  if (size_ == 0) {
    ring_[head_] = {sample, 0.0};
    size_ = 1;
    has_start_ = true;
    start_ = sample.pose;
    return true;
  }
  const Entry& last = at(size_ - 1);
  if (!(sample.t > last.sample.t)) return false;
  if (size_ >= 2 && resting(at(size_ - 2).sample) && resting(last.sample) && resting(sample)) {
    at(size_ - 1).sample.t = sample.t;  // extend the resting run (its first pose stays)
    return true;
  }
  // Distance travelled from the wheels, not from the published positions: exact under the
  // world's zero-order hold (the sample's velocity is what the robot did since the last
  // state), and blind to position noise, which would otherwise make a stopped target
  // appear to keep moving.
  const double s = last.s + std::abs(sample.velocity.u) * (sample.t - last.sample.t);
  if (size_ == ring_.size()) {  // full: drop the oldest
    head_ = (head_ + 1) % ring_.size();
    --size_;
    overflowed_ = true;
    has_start_ = false;
  }
  at(size_) = {sample, s};
  ++size_;
  return true;
}

// Index of the last entry of `v` with key(entry) <= value (0 if none).
template <typename View, typename Key>
std::size_t last_not_above(const View& v, double value, Key key) noexcept {
  std::size_t lo = 0, hi = v.size();  // first index with key > value lies in [lo, hi]
  while (lo < hi) {
    const std::size_t mid = lo + (hi - lo) / 2;
    if (key(v[mid]) <= value) {
      lo = mid + 1;
    } else {
      hi = mid;
    }
  }
  return lo == 0 ? 0 : lo - 1;
}

std::optional<Reference> PathHistory::reference(const Spacing& spacing) const noexcept {
  if (size_ == 0) return std::nullopt;
  return reference_in(View{*this, nullptr}, spacing);
}

std::optional<Reference> PathHistory::reference(const Spacing& spacing, double now) const noexcept {
  if (size_ == 0) return std::nullopt;
  const Entry& last = at(size_ - 1);
  const double age = now - last.sample.t;
  if (!(age > 0.0) || !std::isfinite(age)) return reference_in(View{*this, nullptr}, spacing);
  const Velocity& v = last.sample.velocity;
  const Entry extra{{now, integrate_exact(last.sample.pose, v, age), v}, last.s + std::abs(v.u) * age};
  return reference_in(View{*this, &extra}, spacing);
}

std::optional<Reference> PathHistory::reference_in(const View& v, const Spacing& spacing) const noexcept {
  const std::size_t n = v.size();
  const Entry& now = v[n - 1];
  const Entry& first = v[0];
  const double s_goal = now.s - spacing.d0;
  const double t_goal = now.sample.t - spacing.gap_s;

  // s_T(t - gap_s): the target's distance travelled gap_s ago (0 before its first sample).
  const auto t_key = [](const Entry& e) { return e.sample.t; };
  const std::size_t i = last_not_above(v, t_goal, t_key);
  double w = 0.0;
  double s_time = first.s;
  if (t_goal >= first.sample.t && i + 1 < n) {
    const Entry& a = v[i];
    const Entry& b = v[i + 1];
    w = (t_goal - a.sample.t) / (b.sample.t - a.sample.t);
    s_time = a.s + w * (b.s - a.s);
  } else if (t_goal >= first.sample.t) {
    s_time = now.s;  // gap_s = 0
  }

  Reference ref;
  // An infinite gap_s is the pure distance policy: no time term at all.
  if (std::isfinite(spacing.gap_s) && s_time <= s_goal) {  // time term is the smaller: the target's own past state
    ref.time_branch = true;
    if (t_goal < first.sample.t) {
      ref.pose = first.sample.pose;  // at rest at its start before the first sample
    } else if (i + 1 < n) {
      ref.pose = lerp(v[i].sample.pose, v[i + 1].sample.pose, w);
      ref.velocity = lerp(v[i].sample.velocity, v[i + 1].sample.velocity, w);
    } else {
      ref.pose = now.sample.pose;
      ref.velocity = now.sample.velocity;
    }
    ref.path_gap = now.s - s_time;
    return ref;
  }

  // Distance term: the path point at s_goal, moving at the target's current speed.
  ref.time_branch = false;
  ref.path_gap = spacing.d0;
  const double u_b = std::abs(now.sample.velocity.u);  // ds_T/dt
  if (s_goal < first.s) {
    // Behind the oldest sample: straight back from the start pose (or, if that sample has
    // been dropped, from the oldest one kept).
    const Posture& p0 = has_start_ ? start_ : first.sample.pose;
    const double back = s_goal - first.s;
    ref.pose = {p0.x + back * std::cos(p0.psi), p0.y + back * std::sin(p0.psi), p0.psi};
    ref.velocity = {u_b, 0.0};
    return ref;
  }
  const auto s_key = [](const Entry& e) { return e.s; };
  const std::size_t j = last_not_above(v, s_goal, s_key);
  if (j + 1 >= n) {
    ref.pose = now.sample.pose;
    ref.velocity = {u_b, 0.0};
    return ref;
  }
  const Entry& a = v[j];
  const Entry& b = v[j + 1];
  const double ds = b.s - a.s;  // > 0: s(b) > s_goal >= s(a)
  const double kappa = wrap_angle(b.sample.pose.psi - a.sample.pose.psi) / ds;  // [1/m]
  ref.pose = lerp(a.sample.pose, b.sample.pose, (s_goal - a.s) / ds);
  ref.velocity = {u_b, u_b * kappa};
  return ref;
}

std::optional<PathHistory::End> PathHistory::newest() const noexcept {
  if (size_ == 0) return std::nullopt;
  const Entry& e = at(size_ - 1);
  return End{e.sample, e.s};
}

std::optional<PathHistory::Point> PathHistory::point_at(double s) const noexcept {
  if (size_ == 0 || !std::isfinite(s)) return std::nullopt;
  const Entry& first = at(0);
  const Entry& last = at(size_ - 1);
  if (s < first.s) {
    const Posture& p0 = has_start_ ? start_ : first.sample.pose;
    const double back = s - first.s;
    return Point{{p0.x + back * std::cos(p0.psi), p0.y + back * std::sin(p0.psi), p0.psi}, 0.0};
  }
  if (s >= last.s) {
    const Velocity& v = last.sample.velocity;
    const double u = std::abs(v.u);
    if (!(u > 0.0) || s == last.s) return Point{last.sample.pose, u > 0.0 ? v.r / v.u : 0.0};
    return Point{integrate_exact(last.sample.pose, v, (s - last.s) / u), v.r / v.u};
  }
  const View v{*this, nullptr};
  const std::size_t j = last_not_above(v, s, [](const Entry& e) { return e.s; });
  const Entry& a = v[j];
  const Entry& b = v[j + 1];
  const double ds = b.s - a.s;  // > 0: s(b) > s >= s(a)
  return Point{lerp(a.sample.pose, b.sample.pose, (s - a.s) / ds), wrap_angle(b.sample.pose.psi - a.sample.pose.psi) / ds};
}

void PathHistory::prune_behind(double s) noexcept {
  while (size_ > 2 && at(1).s <= s) {
    head_ = (head_ + 1) % ring_.size();
    --size_;
    has_start_ = false;
  }
}

void PathHistory::prune(const Spacing& spacing) noexcept {
  if (size_ < 3) return;
  const Entry& now = at(size_ - 1);
  const double s_goal = now.s - spacing.d0;
  const double t_goal = now.sample.t - spacing.gap_s;
  // Entry 1 no later than both goals means entry 0 is never needed again (with no time
  // term, t_goal = -inf is ignored).
  const bool time_term = std::isfinite(spacing.gap_s);
  while (size_ > 2 && (!time_term || at(1).sample.t <= t_goal) && at(1).s <= s_goal) {
    head_ = (head_ + 1) % ring_.size();
    --size_;
    has_start_ = false;
  }
}

}  // namespace twr::core
