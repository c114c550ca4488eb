#pragma once
// A follower's reference in a convoy: a point on its target's past path.
//
// The target's path is parametrised by s, the distance it has travelled (integrated from
// its published speed, so position noise does not move it). The reference is
// the path point at
//   s_ref(t) = min(s_T(t - gap_s), s_T(t) - d0),
// so a follower trails by a time gap at speed and stops d0 behind a stopped target. With
// gap_s = infinity the time term is dropped: s_ref = s_T(t) - d0, a pure distance gap. The
// path is extended straight back from the target's start pose for s < 0, and the target
// is taken to have been at rest at its start pose before its first sample. With
// gap_s = 0 and d0 = 0 the reference is the target's current posture (the paper).

#include <cstddef>
#include <limits>
#include <optional>
#include <vector>

#include "core/posture.hpp"
#include "core/unicycle.hpp"

namespace twr::core {

struct Spacing {
  double gap_s = 1.0;  ///< time gap [s], >= 0; infinity for a pure distance gap
  double d0 = 0.5;     ///< standstill (or pure) distance gap [m], >= 0

  /// A pure distance gap: the point gap_m metres behind the target along its path.
  static Spacing distance(double gap_m) {
    return {std::numeric_limits<double>::infinity(), gap_m};
  }
  /// Throws std::invalid_argument naming the field and value.
  void validate() const;
};

/// One state of the target, as the world published it.
struct TargetSample {
  double t = 0.0;     ///< sim time [s]
  Posture pose;
  Velocity velocity;  ///< over the step that ended at t
};

struct Reference {
  Posture pose;
  Velocity velocity;  ///< u_b = ds_ref/dt, r_b = u_b * path curvature (time branch: the target's)
  double path_gap = 0.0;  ///< s_T(t) - s_ref(t) [m]
  bool time_branch = true;  ///< which term of the min() was the smaller
};

/// The target's recent path in a fixed-capacity ring (no allocation after construction).
class PathHistory {
 public:
  /// capacity >= 2 samples; throws std::invalid_argument otherwise.
  explicit PathHistory(std::size_t capacity);

  /// Appends the target's state. Samples not newer than the last, or not finite, are
  /// ignored (returns false). A run of samples at rest (u = r = 0) is kept as its first and
  /// last sample. When full, the oldest sample is dropped and overflowed() turns true.
  bool push(const TargetSample& sample) noexcept;

  /// Reference at the newest sample's time; std::nullopt before the first sample.
  std::optional<Reference> reference(const Spacing& spacing) const noexcept;
  /// Reference at time `now`, later than the newest sample: the path is extended by the
  /// newest sample's pose predicted forward at its velocity (eq. 1) to `now` (delay
  /// compensation). `now` not later than the newest sample: the same as reference().
  std::optional<Reference> reference(const Spacing& spacing, double now) const noexcept;

  /// Drops samples no later reference under `spacing` can need (both terms of the min()
  /// only move forward).
  void prune(const Spacing& spacing) noexcept;

  std::size_t size() const noexcept { return size_; }
  bool overflowed() const noexcept { return overflowed_; }
  /// Distance the target has travelled since its first sample [m].
  double travelled() const noexcept;

 private:
  struct Entry {
    TargetSample sample;
    double s;  // distance travelled [m]
  };
  const Entry& at(std::size_t i) const noexcept { return ring_[(head_ + i) % ring_.size()]; }
  Entry& at(std::size_t i) noexcept { return ring_[(head_ + i) % ring_.size()]; }
  // The history's entries, optionally followed by one predicted entry.
  struct View {
    const PathHistory& h;
    const Entry* extra;
    std::size_t size() const noexcept { return h.size_ + (extra ? 1 : 0); }
    const Entry& operator[](std::size_t i) const noexcept { return i < h.size_ ? h.at(i) : *extra; }
  };
  std::optional<Reference> reference_in(const View& v, const Spacing& spacing) const noexcept;

  std::vector<Entry> ring_;
  std::size_t head_ = 0;
  std::size_t size_ = 0;
  bool overflowed_ = false;
  bool has_start_ = false;  // the very first sample is still at the front
  Posture start_;
};

}  // namespace twr::core
