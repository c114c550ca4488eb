#include "core/trackers.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace twr::core {

LasTracker::LasTracker(const LasConfig& config)
    : config_(config), design_(design_las_gains(config.poles)) {
  config_.envelope.validate();
  if (!(config_.u_floor > 0.0) || !std::isfinite(config_.u_floor)) {
    std::ostringstream msg;
    msg << "LasConfig.u_floor must be finite and > 0 (got " << config_.u_floor << ")";
    throw std::invalid_argument(msg.str());
  }
}

LasGains LasTracker::gains_at(double u_b) const noexcept {
  if (config_.schedule == GainSchedule::kFixed) return design_.gains;
  const double magnitude = std::max(std::abs(u_b), config_.u_floor);
  const double u_s = u_b < 0.0 ? -magnitude : magnitude;
  const double w = config_.poles.omega_n;
  return {design_.gains.k11, w * w / u_s, design_.gains.k23};  // eq. (25) at u_b = u_s
}

std::optional<Velocity> LasTracker::command(const PostureError& e,
                                            const Velocity& ref) const noexcept {
  if (!is_finite(e) || !is_finite(ref)) return std::nullopt;
  const LasGains k = gains_at(ref.u);
  // eq. (15)/(33): [u_b - u_a, r_b - r_a] = -K [x_e, y_e, psi_e].
  const Velocity raw{ref.u + k.k11 * e.x_e, ref.r + k.k22 * e.y_e + k.k23 * e.psi_e};
  if (!is_finite(raw)) return std::nullopt;  // huge errors times huge gains
  return saturate(raw, config_.envelope);
}

GasTracker::GasTracker(const GasConfig& config) : config_(config) {
  const auto check = [](const char* name, double value) {
    if (!(value > 0.0) || !std::isfinite(value)) {
      std::ostringstream msg;
      msg << "GasGains." << name << " must be finite and > 0 (got " << value << ")";
      throw std::invalid_argument(msg.str());
    }
  };
  check("c0", config.gains.c0);
  check("c1", config.gains.c1);
  check("c2", config.gains.c2);
  config_.envelope.validate();
}

std::optional<Velocity> GasTracker::command(const PostureError& e,
                                            const Velocity& ref) const noexcept {
  if (!is_finite(e) || !is_finite(ref)) return std::nullopt;
  const GasGains& c = config_.gains;
  const Velocity raw{ref.u * std::cos(e.psi_e) + c.c1 * e.x_e,                     // eq. (36)
                     ref.r + c.c0 * ref.u * e.y_e + c.c2 * std::sin(e.psi_e)};  // eq. (37)
  if (!is_finite(raw)) return std::nullopt;
  return saturate(raw, config_.envelope);
}

}  // namespace twr::core
