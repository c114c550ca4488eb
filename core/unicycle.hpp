#pragma once
// Unicycle kinematics of a two-wheeled robot, eq. (1):
//   x' = u cos(psi),  y' = u sin(psi),  psi' = r.

#include "core/posture.hpp"

namespace twr::core {

/// Body-frame velocity of a robot (also a velocity command).
struct Velocity {
  double u = 0.0;  ///< linear speed along the body x-axis [m/s]
  double r = 0.0;  ///< yaw rate [rad/s]
};

bool is_finite(const Velocity& v);

/// Exact solution of eq. (1) over `dt` [s] for (u, r) held constant: an arc of radius
/// u / r, or a straight segment when r = 0. The result's psi is wrapped to (-pi, pi].
/// Written with sinc(r dt / 2) so that the straight-line limit is smooth.
Posture integrate_exact(const Posture& p, const Velocity& v, double dt);

/// One classical fourth-order Runge-Kutta step of eq. (1), for comparison.
Posture integrate_rk4(const Posture& p, const Velocity& v, double dt);

}  // namespace twr::core
