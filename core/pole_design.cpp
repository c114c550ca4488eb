#include "core/pole_design.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace twr::core {
namespace {

void require_finite(const char* name, double value) {
  if (!std::isfinite(value)) {
    std::ostringstream msg;
    msg << "PoleSpec." << name << " must be finite (got " << value << ")";
    throw std::invalid_argument(msg.str());
  }
}

}  // namespace

LasDesign design_las_gains(const PoleSpec& spec) {
  require_finite("tau", spec.tau);
  require_finite("zeta", spec.zeta);
  require_finite("omega_n", spec.omega_n);
  require_finite("u_design", spec.u_design);
  if (spec.tau == 0.0) throw std::invalid_argument("PoleSpec.tau must be > 0 (got 0)");
  if (spec.tau > 0.0 && !std::isfinite(1.0 / spec.tau)) {
    std::ostringstream msg;
    msg << "PoleSpec.tau is too small: 1/tau overflows (got " << spec.tau << ")";
    throw std::invalid_argument(msg.str());
  }
  if (spec.u_design == 0.0) {
    throw std::invalid_argument(
        "PoleSpec.u_design must be non-zero (got 0): k22 = omega_n^2 / u_design, eq. (25)");
  }
  // eq. (25) against eq. (24).
  const LasGains gains{1.0 / spec.tau, spec.omega_n * spec.omega_n / spec.u_design,
                       2.0 * spec.zeta * spec.omega_n};
  try {
    check_stability_criteria(gains, spec.u_design);
    // (30) holds for zeta < 0 and omega_n < 0 together, but eq. (25) means both > 0.
    if (!(spec.zeta > 0.0) || !(spec.omega_n > 0.0)) {
      std::ostringstream msg;
      msg << "eq. (25) needs zeta > 0 and omega_n > 0";
      throw std::invalid_argument(msg.str());
    }
  } catch (const std::invalid_argument& e) {
    std::ostringstream msg;
    msg << e.what() << " from tau = " << spec.tau << ", zeta = " << spec.zeta
        << ", omega_n = " << spec.omega_n << ", u_design = " << spec.u_design;
    throw std::invalid_argument(msg.str());
  }
  return {gains, closed_loop_poles(gains, spec.u_design)};
}

Eigen::Matrix3d closed_loop_matrix(const LasGains& gains, double u_b, double r_a) {
  Eigen::Matrix3d g;  // eq. (13)
  g << 0.0, r_a, 0.0,  //
      -r_a, 0.0, u_b,  //
      0.0, 0.0, 0.0;
  Eigen::Matrix<double, 3, 2> h;
  h << 1.0, 0.0,  //
      0.0, 0.0,   //
      0.0, 1.0;
  Eigen::Matrix<double, 2, 3> k;  // eq. (21)
  k << gains.k11, 0.0, 0.0,       //
      0.0, gains.k22, gains.k23;
  return g - h * k;  // eq. (18)
}

Eigen::Vector3cd closed_loop_poles(const LasGains& gains, double u_b, double r_a) {
  const Eigen::EigenSolver<Eigen::Matrix3d> solver(closed_loop_matrix(gains, u_b, r_a),
                                                   /*computeEigenvectors=*/false);
  std::array<std::complex<double>, 3> p{solver.eigenvalues()[0], solver.eigenvalues()[1],
                                        solver.eigenvalues()[2]};
  std::sort(p.begin(), p.end(), [](const auto& a, const auto& b) {
    if (a.real() != b.real()) return a.real() > b.real();
    return a.imag() > b.imag();
  });
  return {p[0], p[1], p[2]};
}

void check_stability_criteria(const LasGains& gains, double u_b) {
  std::ostringstream msg;
  if (!(gains.k11 > 0.0)) {
    msg << "stability criterion (30) k11 > 0 fails: k11 = " << gains.k11;
  } else if (!(gains.k23 > 0.0)) {
    msg << "stability criterion (30) k23 > 0 fails: k23 = " << gains.k23;
  } else if (!(u_b * gains.k22 > 0.0)) {
    msg << "stability criterion (30) u_b k22 > 0 fails: u_b = " << u_b << ", k22 = " << gains.k22;
  } else {
    return;
  }
  throw std::invalid_argument(msg.str());
}

}  // namespace twr::core
