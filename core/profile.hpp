#pragma once
// Leader velocity profiles: pure functions of simulation time.

#include "core/unicycle.hpp"

namespace twr::core {

/// The paper's reference motion, eq. (32): u_b = 1 m/s for 2 pi seconds, r_b = +1 rad/s
/// then -1 rad/s: two half circles of radius 1 m forming an S.
///
/// A command sampled at time t is held over [t, t + dt) (zero-order hold), so the pieces
/// are half-open on the right: r_b = +1 on [0, pi), -1 on [pi, 2 pi), and the robot is
/// stopped (0, 0) from 2 pi on and for t < 0. The paper's (0, pi] and (pi, 2 pi] differ
/// from this only at the switching instants. NaN in, (0, 0) out.
Velocity paper_profile(double t);

/// The paper scenario's duration, 2 pi [s].
inline constexpr double kPaperDuration = 2.0 * kPi;

}  // namespace twr::core
