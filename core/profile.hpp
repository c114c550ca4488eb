#pragma once
// Leader velocity profiles: pure functions of simulation time.

#include <string>
#include <variant>
#include <vector>

#include "core/posture.hpp"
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

/// Constant turn: u = speed, r = speed / radius (radius < 0 turns right).
struct CircleProfile {
  double speed = 1.0;   ///< [m/s]
  double radius = 3.0;  ///< [m], != 0
};

/// Two tangent circles of the same radius: a full left circle, then a full right one.
struct FigureEightProfile {
  double speed = 1.0;   ///< [m/s]
  double radius = 2.0;  ///< [m], > 0
};

/// Straight line, alternating drive and stop, with linear speed ramps.
struct StopAndGoProfile {
  double speed = 1.0;  ///< cruise speed [m/s]
  double accel = 0.5;  ///< ramp acceleration [m/s^2], > 0
  double go_s = 5.0;   ///< time at cruise speed per cycle [s]
  double stop_s = 3.0; ///< time stopped per cycle [s]
};

/// Visits points in order from the start pose: turn in place toward the next point at
/// `turn_rate`, then drive straight to it at `speed`; stops at the last.
struct WaypointProfile {
  struct Point {
    double x = 0.0;  ///< [m]
    double y = 0.0;  ///< [m]
  };
  std::vector<Point> points;
  double speed = 1.0;      ///< [m/s], > 0
  double turn_rate = 1.0;  ///< [rad/s], > 0
};

/// One leader profile, runnable for `duration` seconds from `start`; stopped after.
class LeaderProfile {
 public:
  using Shape = std::variant<std::monostate, CircleProfile, FigureEightProfile,
                             StopAndGoProfile, WaypointProfile>;  // monostate = the paper

  /// `start_accel` [m/s^2] ramps the speed up from rest at the start (0 = none: the
  /// shape's speed at once, as the paper does). The shape runs on a warped clock during
  /// the ramp, so the path is exactly the shape's, switching legs and lobes included.
  /// Throws std::invalid_argument naming the field and value.
  LeaderProfile(Shape shape, Posture start, double duration, double start_accel = 0.0);

  /// Velocity to hold over [t, t + dt). Never throws; t outside [0, duration) gives (0, 0).
  Velocity at(double t) const noexcept;
  const std::string& name() const noexcept { return name_; }
  double duration() const noexcept { return duration_; }

 private:
  // A waypoint route becomes legs of constant velocity.
  struct Leg {
    double t_end;  // [s]
    Velocity v;
  };
  Shape shape_;
  double duration_;
  double start_accel_;
  double nominal_speed_ = 1.0;  // the shape's cruise speed, what the ramp ramps to [m/s]
  std::string name_;
  std::vector<Leg> legs_;
};

}  // namespace twr::core
