#pragma once
// twr-design gains: a LAS design from (tau, zeta, omega_n, u_b) with its closed-loop poles,
// which part of the characteristic dominates, criteria (30), and the step response of the
// linearised closed loop, eq. (22).

#include <complex>
#include <string>
#include <vector>

#include "core/pole_design.hpp"

namespace twr::design {

/// Which factor of eq. (25) sets the slowest closed-loop motion.
enum class DominantPart { kFirstOrder, kSecondOrder, kNeither };

struct GainsReport {
  core::PoleSpec spec;
  core::LasDesign design;             ///< K and the poles of G - HK at u_b = spec.u_design
  std::complex<double> first_order;   ///< the pole of (lambda + k11) [1/s]
  std::complex<double> second_order;  ///< the pole of the quadratic with imag >= 0 [1/s]
  DominantPart dominant = DominantPart::kNeither;
  /// Re of the faster part over Re of the slower part (>= 1): how strongly the slower part
  /// dominates; 1 means the two are equally fast.
  double ratio = 1.0;
};

/// Designs the gains (core::design_las_gains: throws std::invalid_argument naming the field
/// or the failing criterion (30)) and sorts its poles into the two parts of eq. (24).
GainsReport gains_report(const core::PoleSpec& spec);

/// The report as text: spec, K, the poles, dominance and the criteria (30) check.
std::string gains_text(const GainsReport& report);

/// Linearised closed loop xi' = (G - HK) xi, eq. (22), sampled by the matrix exponential.
/// Columns: the response 1 - x_e(t) to a unit step of the reference along x (x_e(0) = 1),
/// and 1 - y_e(t) and -psi_e(t) to a unit step along y (y_e(0) = 1).
struct StepResponse {
  std::vector<double> t;       ///< [s]
  std::vector<double> x_step;  ///< 1 - x_e [m] (x step)
  std::vector<double> y_step;  ///< 1 - y_e [m] (y step)
  std::vector<double> psi;     ///< -psi_e [rad] (y step): the heading turns toward the path
  double settle_x = 0.0;       ///< 2 % settling time of the x step [s] (NaN: not by t_end)
  double settle_y = 0.0;       ///< 2 % settling time of the y step [s]
  double overshoot_y = 0.0;    ///< y step: largest excursion past 1 [m]
};

/// Samples the step responses of `report` over [0, t_end] at step dt [s].
StepResponse step_response(const GainsReport& report, double t_end, double dt);

}  // namespace twr::design
