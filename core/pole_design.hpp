#pragma once
// Pole-domination design of the LAS tracker's gain matrix, eq. (19)-(30).

#include <Eigen/Core>
#include <complex>

namespace twr::core {

/// Desired closed-loop characteristic, eq. (25):
///   (lambda + 1/tau)(lambda^2 + 2 zeta omega_n lambda + omega_n^2) = 0.
struct PoleSpec {
  double tau = 0.1;       ///< time constant of the first-order part [s], > 0
  double zeta = 0.7;      ///< damping of the second-order part [-], > 0
  double omega_n = 10.0;  ///< natural frequency of the second-order part [rad/s], > 0
  double u_design = 1.0;  ///< reference speed the gains are designed at [m/s], != 0
};

/// Non-zero entries of K = [[k11, 0, 0], [0, k22, k23]], eq. (21).
struct LasGains {
  double k11 = 0.0;  ///< x_e -> u [1/s]
  double k22 = 0.0;  ///< y_e -> r [1/(m s)]
  double k23 = 0.0;  ///< psi_e -> r [1/s]
};

/// A design: the gains and the closed-loop poles they give at the design speed.
struct LasDesign {
  LasGains gains;
  /// Eigenvalues of G - HK, eq. (22), at u_b = u_design; ordered by real part, the
  /// slowest (dominant) first, and within a conjugate pair the positive imaginary part first.
  Eigen::Vector3cd poles;
};

/// Matches eq. (24) to eq. (25): k11 = 1/tau, k23 = 2 zeta omega_n, k22 = omega_n^2 / u_design.
/// Throws std::invalid_argument naming the field and value when a field is not finite or
/// u_design is 0, and naming the criterion and the values when (30) fails.
LasDesign design_las_gains(const PoleSpec& spec);

/// Closed-loop matrix G - HK of eq. (17), with G and H from eq. (13) at reference speed
/// `u_b` [m/s] and follower yaw rate `r_a` [rad/s]; r_a = 0 gives eq. (22).
Eigen::Matrix3d closed_loop_matrix(const LasGains& gains, double u_b, double r_a = 0.0);

/// Eigenvalues of closed_loop_matrix(gains, u_b, r_a), computed numerically (not from the
/// factored formula), ordered as in LasDesign::poles.
Eigen::Vector3cd closed_loop_poles(const LasGains& gains, double u_b, double r_a = 0.0);

/// Stability criteria (30): k11 > 0, k23 > 0 and u_b k22 > 0. Throws std::invalid_argument
/// naming the first criterion that fails and the values that fail it.
void check_stability_criteria(const LasGains& gains, double u_b);

}  // namespace twr::core
