#pragma once
// The constant-time-headway (CTH) spacing policy and the string-stability analysis behind
// its defaults (docs/spacing.md).
//
// The reference is a virtual robot on the target's path, at travelled distance s_r with
// speed v_r >= 0. With the target at s_T moving at u_T, the spacing error is
//   delta = (s_T - s_r) - d0 - h v_r
// and the virtual robot accelerates at
//   a_r = (u_T - v_r + lambda delta) / h,   lambda = 1 / h,
// so that delta' = -lambda delta. Laplace-transformed, V_r(s) / U_T(s) = 1 / (1 + h s): the
// reference's speed is the target's through a first-order low-pass, whose gain is below 1 at
// every frequency and whose impulse response is positive. a_r is clamped to the drive's
// limits, v_r to [0, max_speed], and s_r never passes s_T - d0. Behind a target at rest, a
// reference brakes at the constant rate that stops it at its rest point d0 behind (a finite
// stop; the law alone would approach it for ever), and one below 2 cm/s within 2 cm of that
// point stops there (standstill). The follower's tracker then tracks the reference with v_r as its
// feedforward.

#include <cstddef>
#include <limits>
#include <optional>

#include "core/spacing.hpp"

namespace twr::core {

/// What the drive can do, for the reference's speed and acceleration (infinity: no limit).
struct DriveLimits {
  double max_speed = std::numeric_limits<double>::infinity();  ///< [m/s], > 0
  double max_accel = std::numeric_limits<double>::infinity();  ///< [m/s^2], > 0
  /// Throws std::invalid_argument naming the field and value.
  void validate() const;
};

/// The CTH virtual robot (see the file comment). Pure state; time passed in.
class HeadwayReference {
 public:
  HeadwayReference(double headway_s, double d0, DriveLimits limits);

  /// Starts the reference `behind` metres behind a target at s_T (at least d0), at rest.
  void start(double s_target, double behind, double t) noexcept;
  /// Advances to time t with the target at s_T moving at u_T (>= 0). Sub-steps of at most
  /// 10 ms; t not later than the last: no change.
  void advance(double s_target, double u_target, double t) noexcept;

  bool started() const noexcept { return started_; }
  double position() const noexcept { return s_; }  ///< s_r [m]
  double speed() const noexcept { return v_; }     ///< v_r [m/s]
  double headway() const noexcept { return h_; }

  /// The acceleration the law asks for (before the drive's clamp).
  static double law(double headway_s, double d0, double gap, double u_target, double v) noexcept;

 private:
  double h_, d0_;
  DriveLimits limits_;
  bool started_ = false;
  double s_ = 0.0, v_ = 0.0, t_ = 0.0;
};

/// The reference a follower tracks, under either spacing policy: the target's path history
/// plus, for the headway policy, the virtual robot. Offline runner, live follower and the
/// recording scorer share it.
class SpacingReference {
 public:
  /// Throws std::invalid_argument for a bad spacing, limits or capacity.
  SpacingReference(Spacing spacing, DriveLimits limits, std::size_t capacity);

  /// Feeds the target's state (in time order; see PathHistory::push).
  bool observe(const TargetSample& sample) noexcept;
  /// The reference at the newest target sample's time, or at `now` (later) with the target's
  /// path predicted past its newest sample. `own` places a headway reference at its start
  /// (no nearer than d0 behind the target, at the follower's own distance behind it when
  /// that is larger). std::nullopt before the first target sample.
  std::optional<Reference> at(const Posture& own,
                              std::optional<double> now = std::nullopt) noexcept;
  /// The reference at `now` without predicting the target: the headway reference's virtual
  /// robot runs on the follower's clock with the target's newest state held (a late or lost
  /// target state does not stall it); the path-delay reference is the one at the newest
  /// target sample's time, as at(own).
  std::optional<Reference> at_held(const Posture& own, double now) noexcept;

  const Spacing& spacing() const noexcept { return spacing_; }
  SpacingPolicy policy() const noexcept { return policy_; }
  const PathHistory& history() const noexcept { return history_; }

 private:
  std::optional<Reference> headway_at(const Posture& own, double t, bool predict) noexcept;

  Spacing spacing_;
  SpacingPolicy policy_;
  PathHistory history_;
  HeadwayReference headway_;
};

/// The linearised longitudinal loop of one link (docs/spacing.md): the reference's
/// 1 / (1 + h s) times the tracker's T(s) = e^{-s theta} (s + k) / (s + k e^{-s tau}), with
/// k the tracker's x_e gain (k11 for LAS, c1 for GAS), tau the delay inside the tracking loop
/// (one step of actuation plus the own state's age) and theta the feedforward's delay (it
/// does not change the gain). |G(j omega)|^2 for the headway policy.
double headway_link_gain_sq(double headway_s, double k, double tau, double omega) noexcept;

/// Smallest headway h with |G(j omega)| <= 1 at every omega (bisection over a log grid of
/// omega from 1e-3 to 1e3 rad/s), or infinity when the tracking loop itself is unstable
/// (k tau >= pi / 2). The low-frequency limit of the condition is h >= sqrt(2 tau / k).
double min_string_stable_headway(double k, double tau) noexcept;

}  // namespace twr::core
