#pragma once
// How well a recorded convoy tracked, judged from the true states alone: each follower's
// reference is rebuilt from its target's recorded states with the convoy's spacing
// policy (core/headway.hpp: the headway policy's virtual robot is replayed on the target's
// true states), so an error the follower could not see (its inputs were delayed or lost) is
// counted too.

#include <functional>
#include <limits>
#include <vector>

#include "core/defaults.hpp"
#include "core/headway.hpp"
#include "plot/recording.hpp"

namespace twr::plot {

struct FollowerScore {
  int id = 0;
  int target = 0;
  int position = 0;        ///< 1: right behind the leader
  double max_error = 0.0;  ///< max |(x_e, y_e)| to the true reference from t_from on [m]
  double rms_error = 0.0;  ///< RMS of the same [m]
  /// Spacing error: x_e, the along-track error to the true reference (eq. 8); its L2
  /// norm over the whole run, sqrt(sum x_e^2 dt) [m s^0.5].
  double spacing_l2 = 0.0;
  /// spacing_l2 over the target's (NaN when the target is the leader): above 1 the error
  /// grows down the chain (string instability).
  double string_ratio = 0.0;
  double peak_x_e = 0.0;    ///< max |x_e| to the true reference over the whole run [m]
  double peak_ratio = 0.0;  ///< peak_x_e over the target's (NaN when the target is the leader)
  bool finite = true;       ///< every recorded state and error was a number
};

struct ConvoyScore {
  std::vector<FollowerScore> followers;  ///< in the recording's order
  double worst_max_error = 0.0;          ///< over the followers [m]
  double worst_rms_error = 0.0;          ///< [m]
  double max_string_ratio = 0.0;         ///< NaN with fewer than two followers in a chain
  double max_peak_ratio = 0.0;           ///< the same for peak_x_e
};

/// The body-frame error (eq. 8) of follower `own` to its true reference, rebuilt from
/// `target`'s recorded states with `spacing` and `drive`, at each of own's rows; NaN in all
/// three where there is no reference yet or a state is not a number. At each own row the
/// reference has seen every target row up to that row's time, so a recording of received
/// samples (MCAP, where best-effort samples may be missing) scores as the world's does.
std::vector<core::PostureError> true_errors(const RobotTrack& own, const RobotTrack& target,
                                            const core::Spacing& spacing, core::DriveLimits drive);

/// The drive limits the reference is bounded by when none are given: the followers'
/// defaults (no wheel-speed bound, core::kDefaultWheelAccel).
inline core::DriveLimits default_drive() {
  return {std::numeric_limits<double>::infinity(), core::kDefaultWheelAccel};
}

/// Scores every follower of `rec` (a robot with a target) against `spacing`, the errors
/// from sim time `t_from` on. Throws std::invalid_argument when a follower's target is
/// not in the recording or its rows do not line up with the target's.
/// Closest approach of any two robots' centres over the recording [m] (infinity with fewer
/// than two robots). Rows are matched by index, as score_convoy matches them.
double closest_approach(const Recording& rec);

/// `drive` bounds the headway reference as the followers' did (their --max-wheel-speed and
/// --max-wheel-accel).
ConvoyScore score_convoy(const Recording& rec, const core::Spacing& spacing, double t_from,
                         core::DriveLimits drive = default_drive());

/// The same with each follower's own spacing: `spacing_of(id)` (a launch file's
/// per-follower gap_s and d0).
ConvoyScore score_convoy(const Recording& rec, const std::function<core::Spacing(int)>& spacing_of,
                         double t_from, core::DriveLimits drive = default_drive());

}  // namespace twr::plot
