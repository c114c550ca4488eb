#pragma once
// Postures of a two-wheeled robot and the posture error between two of them.

namespace twr::core {

inline constexpr double kPi = 3.14159265358979323846;

/// Planar posture in the inertial frame, eq. (3).
struct Posture {
  double x = 0.0;    ///< [m]
  double y = 0.0;    ///< [m]
  double psi = 0.0;  ///< heading from the inertial x-axis [rad]
};

/// Posture error of a reference B seen from robot A, in A's body frame, eq. (6).
struct PostureError {
  double x_e = 0.0;    ///< along A's heading [m]
  double y_e = 0.0;    ///< to A's left [m]
  double psi_e = 0.0;  ///< psi_b - psi_a, wrapped to (-pi, pi] [rad]
};

/// Wraps an angle to (-pi, pi] [rad]. NaN and Inf map to NaN.
double wrap_angle(double angle);

/// Body-frame posture error of reference `b` relative to robot `a`, eq. (4)-(8):
///   x_e =  cos(psi_a) (x_b - x_a) + sin(psi_a) (y_b - y_a)
///   y_e = -sin(psi_a) (x_b - x_a) + cos(psi_a) (y_b - y_a)
///   psi_e = wrap(psi_b - psi_a)
PostureError body_frame_error(const Posture& a, const Posture& b);

/// True when every field is finite.
bool is_finite(const Posture& p);
bool is_finite(const PostureError& e);

}  // namespace twr::core
