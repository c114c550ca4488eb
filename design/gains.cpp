#include "design/gains.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <unsupported/Eigen/MatrixFunctions>

#include "core/metrics.hpp"

namespace twr::design {
namespace {

std::string complex_text(std::complex<double> p) {
  char buf[64];
  if (std::abs(p.imag()) < 1e-9 * std::max(1.0, std::abs(p.real()))) {
    std::snprintf(buf, sizeof buf, "%.6g", p.real());
  } else {
    std::snprintf(buf, sizeof buf, "%.6g %c j%.6g", p.real(), p.imag() < 0 ? '-' : '+',
                  std::abs(p.imag()));
  }
  return buf;
}

std::string criterion_line(const char* name, double value) {
  std::ostringstream out;
  out << "  " << name << " = " << value << (value > 0.0 ? " > 0: holds" : " <= 0: FAILS") << "\n";
  return out.str();
}

}  // namespace

GainsReport gains_report(const core::PoleSpec& spec) {
  GainsReport r;
  r.spec = spec;
  r.design = core::design_las_gains(spec);
  // At r_a = 0 the matrix of eq. (22) is block diagonal: x_e alone gives -k11, eq. (24); the
  // other two poles are those of lambda^2 + k23 lambda + u_b k22.
  const Eigen::Vector3cd& p = r.design.poles;
  int first = 0;
  for (int i = 1; i < 3; ++i) {
    if (std::abs(p[i] + r.design.gains.k11) < std::abs(p[first] + r.design.gains.k11)) first = i;
  }
  r.first_order = p[first];
  r.second_order = p[first == 0 ? 1 : 0];
  for (int i = 0; i < 3; ++i) {
    if (i != first && p[i].imag() > r.second_order.imag()) r.second_order = p[i];
  }
  // The slower part is the one whose slowest pole has the larger real part. For real
  // second-order poles (zeta >= 1) the slower of the two counts.
  double slow2 = r.second_order.real();
  for (int i = 0; i < 3; ++i) {
    if (i != first) slow2 = std::max(slow2, p[i].real());
  }
  const double slow1 = r.first_order.real();
  const double tolerance = 1e-9 * std::max(std::abs(slow1), std::abs(slow2));
  if (std::abs(slow1 - slow2) <= tolerance) {
    r.dominant = DominantPart::kNeither;
    r.ratio = 1.0;
  } else if (slow1 > slow2) {
    r.dominant = DominantPart::kFirstOrder;
    r.ratio = slow2 / slow1;
  } else {
    r.dominant = DominantPart::kSecondOrder;
    r.ratio = slow1 / slow2;
  }
  return r;
}

std::string gains_text(const GainsReport& r) {
  const core::LasGains& k = r.design.gains;
  std::ostringstream out;
  out << "LAS design, eq. (25): tau = " << r.spec.tau << " s, zeta = " << r.spec.zeta
      << ", omega_n = " << r.spec.omega_n << " rad/s, u_b = " << r.spec.u_design << " m/s\n";
  char row[128];
  out << "K, eq. (21):\n";
  std::snprintf(row, sizeof row, "  [ %10.6g %10.6g %10.6g ]\n", k.k11, 0.0, 0.0);
  out << row;
  std::snprintf(row, sizeof row, "  [ %10.6g %10.6g %10.6g ]\n", 0.0, k.k22, k.k23);
  out << row;
  out << "closed-loop poles of G - HK, eq. (22), at u_b = " << r.spec.u_design << ":";
  for (int i = 0; i < 3; ++i) out << (i ? ", " : " ") << complex_text(r.design.poles[i]);
  out << "\n  first-order part (lambda + k11): " << complex_text(r.first_order)
      << "\n  second-order part (lambda^2 + k23 lambda + u_b k22): " << complex_text(r.second_order)
      << (std::abs(r.second_order.imag()) > 0.0 ? " and its conjugate" : "") << "\n";
  out << "dominant: ";
  char ratio[32];
  std::snprintf(ratio, sizeof ratio, "%.3g", r.ratio);
  switch (r.dominant) {
    case DominantPart::kFirstOrder:
      out << "the first-order part (x_e, set by tau): the second-order part is " << ratio
          << "x faster\n";
      break;
    case DominantPart::kSecondOrder:
      out << "the second-order part (y_e and psi_e, set by zeta and omega_n): the first-order "
             "pole is "
          << ratio << "x faster\n";
      break;
    case DominantPart::kNeither:
      out << "neither: both parts have the same slowest real part\n";
      break;
  }
  out << "stability criteria (30) at u_b = " << r.spec.u_design << ":\n"
      << criterion_line("k11", k.k11) << criterion_line("k23", k.k23)
      << criterion_line("u_b k22", r.spec.u_design * k.k22);
  return out.str();
}

StepResponse step_response(const GainsReport& r, double t_end, double dt) {
  const Eigen::Matrix3d a = core::closed_loop_matrix(r.design.gains, r.spec.u_design);
  const Eigen::Matrix3d step = (a * dt).exp();  // xi(t + dt) = exp(A dt) xi(t)
  StepResponse s;
  Eigen::Vector3d x{1.0, 0.0, 0.0};
  Eigen::Vector3d y{0.0, 1.0, 0.0};
  std::vector<double> ex, ey;
  const auto n = static_cast<std::size_t>(std::floor(t_end / dt + 1e-9));
  for (std::size_t k = 0; k <= n; ++k) {
    s.t.push_back(static_cast<double>(k) * dt);
    s.x_step.push_back(1.0 - x[0]);
    s.y_step.push_back(1.0 - y[1]);
    s.psi.push_back(-y[2]);
    ex.push_back(x[0]);
    ey.push_back(y[1]);
    x = step * x;
    y = step * y;
  }
  s.settle_x = core::settling_time(s.t, ex, 0.02);
  s.settle_y = core::settling_time(s.t, ey, 0.02);
  s.overshoot_y = core::overshoot(ey);
  return s;
}

}  // namespace twr::design
