#include "core/unicycle.hpp"

#include <cmath>

namespace twr::core {
namespace {

// sin(h) / h, with its Taylor series near 0 where the quotient loses precision.
double sinc(double h) {
  if (std::abs(h) < 1e-4) return 1.0 - h * h / 6.0;
  return std::sin(h) / h;
}

}  // namespace

bool is_finite(const Velocity& v) { return std::isfinite(v.u) && std::isfinite(v.r); }

Posture integrate_exact(const Posture& p, const Velocity& v, double dt) {
  // Over a step the heading moves by dpsi = r dt; the chord of the arc has length
  // u dt sinc(dpsi / 2) and points along the mid-step heading psi + dpsi / 2.
  const double half = 0.5 * v.r * dt;
  const double chord = v.u * dt * sinc(half);
  const double mid = p.psi + half;
  return {p.x + chord * std::cos(mid), p.y + chord * std::sin(mid), wrap_angle(p.psi + v.r * dt)};
}

Posture integrate_rk4(const Posture& p, const Velocity& v, double dt) {
  // State derivative of eq. (1) at heading psi (x and y do not enter it).
  auto f = [&v](double psi) { return Posture{v.u * std::cos(psi), v.u * std::sin(psi), v.r}; };
  const Posture k1 = f(p.psi);
  const Posture k2 = f(p.psi + 0.5 * dt * k1.psi);
  const Posture k3 = f(p.psi + 0.5 * dt * k2.psi);
  const Posture k4 = f(p.psi + dt * k3.psi);
  const double w = dt / 6.0;
  return {p.x + w * (k1.x + 2.0 * k2.x + 2.0 * k3.x + k4.x),
          p.y + w * (k1.y + 2.0 * k2.y + 2.0 * k3.y + k4.y),
          wrap_angle(p.psi + w * (k1.psi + 2.0 * k2.psi + 2.0 * k3.psi + k4.psi))};
}

}  // namespace twr::core
