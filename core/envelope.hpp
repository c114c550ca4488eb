#pragma once
// The (u, r) envelope of a differential drive: wheel speeds u -+ r b / 2 bounded by v_max.

#include <limits>

#include "core/defaults.hpp"
#include "core/unicycle.hpp"

namespace twr::core {

struct Envelope {
  /// Largest wheel rim speed [m/s]; infinity means no limit. > 0.
  double max_wheel_speed = std::numeric_limits<double>::infinity();
  /// Distance between the wheels' contact points [m]; > 0 when max_wheel_speed is finite.
  double track_width = kDefaultTrackWidth;

  /// Throws std::invalid_argument naming the field and value when the envelope is unusable.
  void validate() const;
  /// True when |u| + |r| b / 2 <= max_wheel_speed (to a relative 1e-12).
  bool contains(const Velocity& v) const;
};

/// Scales (u, r) down by a common factor until both wheel speeds are within the limit.
/// The ratio r / u (the path curvature) is kept, so a saturated robot drives the same arc
/// more slowly. Commands inside the envelope are returned unchanged.
Velocity saturate(const Velocity& v, const Envelope& envelope);

}  // namespace twr::core
