#pragma once
// A follower's reference in a convoy: a point on its target's past path.
//
// Two spacing policies place that point (Spacing::policy; docs/spacing.md derives both):
// - kHeadway (the default for a convoy): a constant time headway. The reference is a
//   virtual robot on the target's path whose speed obeys the CTH law of HeadwayReference
//   (core/headway.hpp): its gap to the target tends to d0 + gap_s * v_ref, and its speed is
//   the target's speed through the low-pass 1 / (1 + gap_s s), string stable by design.
// - kPathDelay (the earlier policy, kept for comparison): the min() of a time term and a
//   distance term, below. Its kink when a target stops makes a chain string unstable.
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
#include <string>
#include <string_view>
#include <vector>

#include "core/posture.hpp"
#include "core/unicycle.hpp"

namespace twr::core {

enum class SpacingPolicy {
  kAuto,       ///< kHeadway when 0 < gap_s < infinity, else kPathDelay (see resolved())
  kHeadway,    ///< constant time headway: gap d0 + gap_s * v_ref (core/headway.hpp)
  kPathDelay,  ///< min(s_T(t - gap_s), s_T(t) - d0) along the target's path
};

/// "auto", "headway" or "path-delay"; throws std::invalid_argument naming the value.
SpacingPolicy parse_spacing_policy(std::string_view name);
std::string_view to_string(SpacingPolicy policy);

struct Spacing {
  double gap_s = 0.5;  ///< time gap (headway) [s], >= 0; infinity for a pure distance gap
  double d0 = 0.5;     ///< standstill (or pure) distance gap [m], >= 0
  SpacingPolicy policy = SpacingPolicy::kAuto;

  /// The policy in force: kAuto is kHeadway for a finite gap_s > 0, and kPathDelay for
  /// gap_s = 0 (the target's own posture when d0 = 0, the paper) or gap_s = infinity.
  SpacingPolicy resolved() const noexcept;
  /// The reference is the target's current posture itself (path delay, gap_s = d0 = 0):
  /// the follower is meant to converge onto its target, as in the paper.
  bool onto_target() const noexcept;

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

  /// The newest sample and the distance travelled up to it; std::nullopt when empty.
  struct End {
    TargetSample sample;
    double s = 0.0;
  };
  std::optional<End> newest() const noexcept;
  /// The path point at travelled distance `s` and the path's curvature there [1/m]:
  /// interpolated between samples, straight back from the start before the first sample,
  /// and along the newest sample's arc (eq. 1 at its velocity) past the newest one.
  struct Point {
    Posture pose;
    double curvature = 0.0;
  };
  std::optional<Point> point_at(double s) const noexcept;
  /// Drops samples that lie wholly behind travelled distance `s` (keeps >= 2 samples).
  void prune_behind(double s) noexcept;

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
