#include "core/safety.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace twr::core {

void SafetyConfig::validate() const {
  std::ostringstream msg;
  if (!(min_gap >= 0.0) || !std::isfinite(min_gap)) {
    msg << "min_gap must be finite and >= 0 (got " << min_gap << ")";
  } else if (!(robot_radius >= 0.0) || !std::isfinite(robot_radius)) {
    msg << "robot_radius must be finite and >= 0 (got " << robot_radius << ")";
  } else if (std::isnan(own_brake) || !(own_brake > 0.0)) {
    msg << "own_brake must be > 0 (got " << own_brake << ")";
  } else if (std::isnan(target_brake) || !(target_brake > 0.0)) {
    msg << "target_brake must be > 0 (got " << target_brake << ")";
  } else {
    return;
  }
  throw std::invalid_argument(msg.str());
}

double safe_speed(double free_gap, double target_speed, double response_s, double step_s,
                  const SafetyConfig& c) noexcept {
  const double u_t = std::max(0.0, target_speed);
  const double target_run =
      std::isfinite(c.target_brake) ? u_t * u_t / (2.0 * c.target_brake) : 0.0;
  const double g = free_gap + std::max(0.0, target_run - u_t * step_s);
  if (!(g > 0.0)) return 0.0;
  const double rho = std::max(0.0, response_s);
  if (!std::isfinite(c.own_brake))
    return rho > 0.0 ? g / rho : std::numeric_limits<double>::infinity();
  const double a = c.own_brake;
  return a * (std::sqrt(rho * rho + 2.0 * g / a) - rho);
}

SafetyOutput safety_filter(const Velocity& wanted, const SafetyInput& in,
                           const SafetyConfig& c) noexcept {
  SafetyOutput out{wanted, false, std::numeric_limits<double>::infinity()};
  if (!c.enabled) return out;
  const double dx = in.target.x - in.own.x, dy = in.target.y - in.own.y;
  const double ahead = dx * std::cos(in.own.psi) + dy * std::sin(in.own.psi);
  if (ahead > 0.0) {
    const double free_gap = std::hypot(dx, dy) - 2.0 * c.robot_radius - c.min_gap;
    const double along = in.target_speed * std::cos(in.target.psi - in.own.psi);
    out.cap = safe_speed(free_gap, along, in.response_s, in.step_s, c);
  }
  const double limit = std::max(0.0, out.cap);
  if (wanted.u > limit || wanted.u < 0.0 || !std::isfinite(wanted.u)) {
    const double u = std::isfinite(wanted.u) ? std::clamp(wanted.u, 0.0, limit) : 0.0;
    // Keep the curvature r / u; a capped stop (u = 0) also stops the turn, a refused
    // reverse keeps it (turning in place moves no robot).
    const double r = !std::isfinite(wanted.r) ? 0.0
                     : wanted.u > 0.0         ? wanted.r * (u / wanted.u)
                                              : wanted.r;
    out.command = {u, r};
    out.bound = true;
  }
  return out;
}

}  // namespace twr::core
