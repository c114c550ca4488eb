#pragma once
// The safety filter: the last word on a follower's forward speed, whatever its tracker or
// spacing policy asks for.
//
// The longitudinal safe distance of the Responsibility-Sensitive Safety model, with both
// robots braking at their wheels' limit: the commanded speed c is capped so that a follower
// moving at c for its response time rho (one step plus the age of its own state) and then
// braking at a_own still stops at least min_gap short of where the robot ahead would stop if
// it braked at once at a_target:
//   c rho + c^2 / (2 a_own) <= d - 2 radius - min_gap + u_T^2 / (2 a_target) - u_T dt,
// with d the centres' distance and u_T the target's speed along the follower's heading
// (>= 0); the last term is the discrete world's shorter braking run. Solving for c:
//   c = a_own (sqrt(rho^2 + 2 G / a_own) - rho),  G the right-hand side (c = 0 when G <= 0).
// The filter acts only on a target ahead of the follower (positive along its heading), keeps
// the command's curvature (r scaled with u) and never lets the follower reverse: it cannot
// see the robot behind it. While the gap is large the command passes unchanged.

#include <limits>

#include "core/defaults.hpp"
#include "core/posture.hpp"
#include "core/unicycle.hpp"

namespace twr::core {

struct SafetyConfig {
  bool enabled = true;
  double min_gap = kDefaultSafetyGap;  ///< free space left between the stopped robots [m], >= 0
  double robot_radius = kDefaultRobotRadius;  ///< of every robot [m], >= 0
  /// Braking of the follower and of its target [m/s^2], > 0 (the wheels' acceleration limit;
  /// infinity: instant stop).
  double own_brake = kDefaultWheelAccel;
  double target_brake = kDefaultWheelAccel;
  /// Throws std::invalid_argument naming the field and value.
  void validate() const;
};

struct SafetyInput {
  Posture own;
  Posture target;
  double target_speed = 0.0;  ///< target's forward speed [m/s]
  double response_s = 0.0;    ///< rho [s], >= 0
  double step_s = 0.0;        ///< the world's step [s], >= 0
};

struct SafetyOutput {
  Velocity command;
  bool bound = false;                                    ///< the command was changed
  double cap = std::numeric_limits<double>::infinity();  ///< largest safe forward speed [m/s]
};

/// Filters `wanted` (see the file comment). Disabled: `wanted` unchanged. Never throws.
SafetyOutput safety_filter(const Velocity& wanted, const SafetyInput& in,
                           const SafetyConfig& config) noexcept;

/// The largest forward speed that keeps the RSS distance to a target whose free gap is
/// `free_gap` (centre distance less 2 radii and min_gap) and whose speed along the follower's
/// heading is `target_speed`.
double safe_speed(double free_gap, double target_speed, double response_s, double step_s,
                  const SafetyConfig& config) noexcept;

}  // namespace twr::core
