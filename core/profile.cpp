#include "core/profile.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace twr::core {
namespace {

void require_positive(const char* field, double value) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    std::ostringstream msg;
    msg << field << " must be finite and > 0 (got " << value << ")";
    throw std::invalid_argument(msg.str());
  }
}

struct Validate {
  std::string operator()(const std::monostate&) const { return "paper"; }
  std::string operator()(const CircleProfile& c) const {
    require_positive("circle.speed", c.speed);
    if (!(std::abs(c.radius) > 0.0) || !std::isfinite(c.radius)) {
      throw std::invalid_argument("circle.radius must be finite and non-zero (got " +
                                  std::to_string(c.radius) + ")");
    }
    return "circle";
  }
  std::string operator()(const FigureEightProfile& f) const {
    require_positive("figure8.speed", f.speed);
    require_positive("figure8.radius", f.radius);
    return "figure8";
  }
  std::string operator()(const StopAndGoProfile& s) const {
    require_positive("stop-and-go.speed", s.speed);
    require_positive("stop-and-go.accel", s.accel);
    require_positive("stop-and-go.go_s", s.go_s);
    require_positive("stop-and-go.stop_s", s.stop_s);
    return "stop-and-go";
  }
  std::string operator()(const WaypointProfile& w) const {
    if (w.points.empty()) throw std::invalid_argument("waypoints: the list is empty");
    require_positive("waypoints.speed", w.speed);
    require_positive("waypoints.turn_rate", w.turn_rate);
    for (std::size_t i = 0; i < w.points.size(); ++i) {
      if (!std::isfinite(w.points[i].x) || !std::isfinite(w.points[i].y)) {
        throw std::invalid_argument("waypoints: point " + std::to_string(i) + " is not finite");
      }
    }
    return "waypoints";
  }
};

}  // namespace

Velocity paper_profile(double t) {
  if (!(t >= 0.0 && t < kPaperDuration)) return {0.0, 0.0};  // also catches NaN
  return {1.0, t < kPi ? 1.0 : -1.0};                          // eq. (32)
}

LeaderProfile::LeaderProfile(Shape shape, Posture start, double duration, double start_accel)
    : shape_(std::move(shape)), duration_(duration), start_accel_(start_accel) {
  if (!(start_accel >= 0.0) || !std::isfinite(start_accel)) {
    std::ostringstream msg;
    msg << "start_accel must be finite and >= 0 (got " << start_accel << ")";
    throw std::invalid_argument(msg.str());
  }
  if (!(duration >= 0.0) || !std::isfinite(duration)) {
    std::ostringstream msg;
    msg << "profile duration must be finite and >= 0 (got " << duration << ")";
    throw std::invalid_argument(msg.str());
  }
  name_ = std::visit(Validate{}, shape_);
  nominal_speed_ = std::visit(
      [](const auto& sh) -> double {
        if constexpr (requires { sh.speed; }) {
          return sh.speed;
        } else {
          return 1.0;  // the paper's u_b
        }
      },
      shape_);
  if (const auto* w = std::get_if<WaypointProfile>(&shape_)) {
    // Plan the legs: turn in place toward each point, then drive straight to it.
    Posture p{start.x, start.y, wrap_angle(start.psi)};
    double t = 0.0;
    for (const auto& q : w->points) {
      const double dx = q.x - p.x;
      const double dy = q.y - p.y;
      const double dist = std::hypot(dx, dy);
      if (dist == 0.0) continue;
      const double turn = wrap_angle(std::atan2(dy, dx) - p.psi);
      if (turn != 0.0) {
        t += std::abs(turn) / w->turn_rate;
        legs_.push_back({t, {0.0, std::copysign(w->turn_rate, turn)}});
      }
      t += dist / w->speed;
      legs_.push_back({t, {w->speed, 0.0}});
      p = {q.x, q.y, std::atan2(dy, dx)};
    }
  }
}

Velocity LeaderProfile::at(double t) const noexcept {
  if (!(t >= 0.0 && t < duration_)) return {};
  struct Eval {
    double t;
    const std::vector<Leg>& legs;
    Velocity operator()(const std::monostate&) const { return paper_profile(t); }
    Velocity operator()(const CircleProfile& c) const { return {c.speed, c.speed / c.radius}; }
    Velocity operator()(const FigureEightProfile& f) const {
      const double lap = 2.0 * kPi * f.radius / f.speed;  // one full circle [s]
      const bool left = std::fmod(t, 2.0 * lap) < lap;
      return {f.speed, (left ? 1.0 : -1.0) * f.speed / f.radius};
    }
    Velocity operator()(const StopAndGoProfile& s) const {
      const double ramp = s.speed / s.accel;
      const double tc = std::fmod(t, 2.0 * ramp + s.go_s + s.stop_s);
      double u = 0.0;
      if (tc < ramp) {
        u = s.accel * tc;
      } else if (tc < ramp + s.go_s) {
        u = s.speed;
      } else if (tc < 2.0 * ramp + s.go_s) {
        u = s.speed - s.accel * (tc - ramp - s.go_s);
      }
      return {u, 0.0};
    }
    Velocity operator()(const WaypointProfile&) const {
      const auto it = std::upper_bound(legs.begin(), legs.end(), t,
                                       [](double v, const Leg& l) { return v < l.t_end; });
      return it == legs.end() ? Velocity{} : it->v;
    }
  };
  // The start ramp runs the shape on a warped clock tau(t) with dtau/dt = scale(t), the
  // speed ramp a t / v up to 1: the shape's velocity times scale(t), evaluated at tau(t),
  // traces exactly the shape's path (legs and lobes that switch on time included), only
  // more slowly at first. tau = a t^2 / (2 v) during the ramp, t - T / 2 after it.
  const double v_ref = nominal_speed_;
  if (start_accel_ > 0.0 && v_ref > 0.0) {
    const double ramp_s = v_ref / start_accel_;
    if (t < ramp_s) {
      const double scale = start_accel_ * t / v_ref;
      const Velocity v = std::visit(Eval{0.5 * start_accel_ * t * t / v_ref, legs_}, shape_);
      return {v.u * scale, v.r * scale};
    }
    return std::visit(Eval{t - 0.5 * ramp_s, legs_}, shape_);
  }
  return std::visit(Eval{t, legs_}, shape_);
}

}  // namespace twr::core
