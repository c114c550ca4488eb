#include "core/envelope.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace twr::core {

void Envelope::validate() const {
  std::ostringstream msg;
  if (std::isnan(max_wheel_speed) || !(max_wheel_speed > 0.0)) {
    msg << "max_wheel_speed must be > 0 (got " << max_wheel_speed << ")";
  } else if (std::isfinite(max_wheel_speed) && !(track_width > 0.0 && std::isfinite(track_width))) {
    msg << "track_width must be finite and > 0 (got " << track_width << ")";
  } else {
    return;
  }
  throw std::invalid_argument(msg.str());
}

bool Envelope::contains(const Velocity& v) const {
  if (!std::isfinite(max_wheel_speed)) return true;
  return std::abs(v.u) + 0.5 * track_width * std::abs(v.r) <= max_wheel_speed * (1.0 + 1e-12);
}

Velocity saturate(const Velocity& v, const Envelope& envelope) {
  if (!std::isfinite(envelope.max_wheel_speed)) return v;
  // The faster wheel moves at |u| + |r| b / 2.
  const double fastest = std::abs(v.u) + 0.5 * envelope.track_width * std::abs(v.r);
  if (fastest <= envelope.max_wheel_speed) return v;
  const double scale = envelope.max_wheel_speed / fastest;
  return {v.u * scale, v.r * scale};
}

}  // namespace twr::core
