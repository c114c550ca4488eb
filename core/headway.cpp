#include "core/headway.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace twr::core {
namespace {
constexpr double kMaxSubstep = 0.01;  // [s]
// Standstill: behind a target at rest, a reference slower than this and this close to its
// rest point (d0 behind the target) stops there, instead of creeping on for ever.
constexpr double kStandstillSpeed = 0.02;  // [m/s]
constexpr double kStandstillBand = 0.02;   // [m]
}  // namespace

void DriveLimits::validate() const {
  std::ostringstream msg;
  if (std::isnan(max_speed) || !(max_speed > 0.0)) {
    msg << "max_speed must be > 0 (got " << max_speed << ")";
  } else if (std::isnan(max_accel) || !(max_accel > 0.0)) {
    msg << "max_accel must be > 0 (got " << max_accel << ")";
  } else {
    return;
  }
  throw std::invalid_argument(msg.str());
}

HeadwayReference::HeadwayReference(double headway_s, double d0, DriveLimits limits)
    : h_(headway_s), d0_(d0), limits_(limits) {}

double HeadwayReference::law(double headway_s, double d0, double gap, double u_target,
                             double v) noexcept {
  const double delta = gap - d0 - headway_s * v;
  return (u_target - v + delta / headway_s) / headway_s;
}

void HeadwayReference::start(double s_target, double behind, double t) noexcept {
  started_ = true;
  s_ = s_target - std::max(d0_, std::isfinite(behind) ? behind : d0_);
  v_ = 0.0;
  t_ = t;
}

void HeadwayReference::advance(double s_target, double u_target, double t) noexcept {
  if (!started_ || !(t > t_) || !std::isfinite(t)) return;
  const double span = t - t_;
  const double n = std::ceil(span / kMaxSubstep - 1e-9);
  const int steps = static_cast<int>(std::clamp(n, 1.0, 1e6));
  const double dt = span / steps;
  const double u_t = std::max(0.0, u_target);
  for (int i = 0; i < steps; ++i) {
    if (u_t == 0.0 && v_ < kStandstillSpeed && s_target - s_ - d0_ <= kStandstillBand) {
      v_ = 0.0;
      continue;
    }
    // The gap at the sub-step's end at the present speed: the law's equilibrium is then
    // exactly d0 + h v at the time the reference is used.
    const double gap = s_target - (s_ + v_ * dt);
    // Behind a target at rest, brake at the constant rate that stops at the rest point
    // (d0 behind it): a finite stop, where the law alone would approach it for ever.
    const double rest = s_target - s_ - d0_;
    const double wanted =
        u_t == 0.0 && rest > 0.0 ? -v_ * v_ / (2.0 * rest) : law(h_, d0_, gap, u_t, v_);
    const double a = std::clamp(wanted, -limits_.max_accel, limits_.max_accel);
    v_ = std::clamp(v_ + a * dt, 0.0, limits_.max_speed);
    s_ += v_ * dt;
    if (s_ > s_target - d0_) {  // never nearer than d0 to the target
      s_ = s_target - d0_;
      v_ = std::min(v_, u_t);
    }
  }
  t_ = t;
}

SpacingReference::SpacingReference(Spacing spacing, DriveLimits limits, std::size_t capacity)
    : spacing_(spacing),
      policy_(spacing.resolved()),
      history_(capacity),
      headway_(spacing.gap_s, spacing.d0, limits) {
  spacing_.validate();
  limits.validate();
}

bool SpacingReference::observe(const TargetSample& sample) noexcept {
  if (!history_.push(sample)) return false;
  if (policy_ == SpacingPolicy::kPathDelay) history_.prune(spacing_);
  return true;
}

std::optional<Reference> SpacingReference::at(const Posture& own,
                                              std::optional<double> now) noexcept {
  if (policy_ == SpacingPolicy::kPathDelay) {
    return now ? history_.reference(spacing_, *now) : history_.reference(spacing_);
  }
  const auto end = history_.newest();
  if (!end) return std::nullopt;
  return headway_at(own, now && *now > end->sample.t ? *now : end->sample.t, true);
}

std::optional<Reference> SpacingReference::at_held(const Posture& own, double now) noexcept {
  if (policy_ == SpacingPolicy::kPathDelay) return history_.reference(spacing_);
  const auto end = history_.newest();
  if (!end) return std::nullopt;
  return headway_at(own, std::max(now, end->sample.t), false);
}

std::optional<Reference> SpacingReference::headway_at(const Posture& own, double t,
                                                      bool predict) noexcept {
  const auto end = history_.newest();
  const double u_t = std::abs(end->sample.velocity.u);
  const double s_t =
      end->s + (predict ? u_t * (t - end->sample.t) : 0.0);  // predicted to t, or held
  if (!headway_.started()) {
    // The follower's distance behind the target along the target's heading.
    const Posture& p = end->sample.pose;
    const double behind = (p.x - own.x) * std::cos(p.psi) + (p.y - own.y) * std::sin(p.psi);
    headway_.start(s_t, behind, t);
  }
  headway_.advance(s_t, u_t, t);
  const auto point = history_.point_at(headway_.position());
  if (!point) return std::nullopt;
  Reference ref;
  ref.pose = point->pose;
  ref.velocity = {headway_.speed(), headway_.speed() * point->curvature};
  ref.path_gap = s_t - headway_.position();
  ref.time_branch = false;
  history_.prune_behind(headway_.position());
  return ref;
}

double headway_link_gain_sq(double h, double k, double tau, double w) noexcept {
  // |T|^2 = (w^2 + k^2) / (w^2 + k^2 - 2 k w sin(w tau)); |1 / (1 + h s)|^2 = 1 / (1 + h^2 w^2).
  const double num = w * w + k * k;
  const double den = (num - 2.0 * k * w * std::sin(w * tau)) * (1.0 + h * h * w * w);
  return num / den;
}

double min_string_stable_headway(double k, double tau) noexcept {
  if (!(k > 0.0) || !(tau >= 0.0) || k * tau >= kPi / 2.0)
    return std::numeric_limits<double>::infinity();
  const auto stable = [&](double h) {
    for (double lw = -3.0; lw <= 3.0; lw += 0.001) {
      if (headway_link_gain_sq(h, k, tau, std::pow(10.0, lw)) > 1.0 + 1e-12) return false;
    }
    return true;
  };
  double lo = 0.0, hi = 1.0;
  while (!stable(hi)) {
    hi *= 2.0;
    if (hi > 1e4) return std::numeric_limits<double>::infinity();
  }
  for (int i = 0; i < 50; ++i) {
    const double mid = 0.5 * (lo + hi);
    (stable(mid) ? hi : lo) = mid;
  }
  return hi;
}

}  // namespace twr::core
