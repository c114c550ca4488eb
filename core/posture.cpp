#include "core/posture.hpp"

#include <cmath>

namespace twr::core {

double wrap_angle(double angle) {
  if (!std::isfinite(angle)) return std::nan("");
  // std::remainder gives [-pi, pi]; move the -pi end to +pi for a half-open range.
  double wrapped = std::remainder(angle, 2.0 * kPi);
  if (wrapped <= -kPi) wrapped += 2.0 * kPi;
  return wrapped;
}

PostureError body_frame_error(const Posture& a, const Posture& b) {
  const double dx = b.x - a.x;
  const double dy = b.y - a.y;
  const double c = std::cos(a.psi);
  const double s = std::sin(a.psi);
  return {c * dx + s * dy, -s * dx + c * dy, wrap_angle(b.psi - a.psi)};
}

bool is_finite(const Posture& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.psi);
}

bool is_finite(const PostureError& e) {
  return std::isfinite(e.x_e) && std::isfinite(e.y_e) && std::isfinite(e.psi_e);
}

}  // namespace twr::core
