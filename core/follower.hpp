#pragma once
// One follower's control step, the same in the offline runner and the live process:
// target history -> reference (spacing) -> body-frame error (eq. 8) -> tracker -> command.

#include <optional>

#include "core/controllers.hpp"
#include "core/spacing.hpp"

namespace twr::core {

struct FollowerStep {
  Velocity command;
  PostureError error;  ///< to the reference, eq. (8)
  Reference reference;
};

class Follower {
 public:
  /// Throws std::invalid_argument for a bad spacing or history capacity.
  /// The history holds 16384 samples by default (0.9 MB): a 1 s gap at up to 8 kHz, or the
  /// d0 term behind a target creeping at 0.05 m/s at 1 kHz; resting runs take two samples.
  Follower(Tracker tracker, Spacing spacing, std::size_t history_capacity = 1 << 14);

  /// Feeds the target's state (in time order; see PathHistory::push).
  bool observe_target(const TargetSample& sample) noexcept;

  /// Command for the follower at posture `own`, against the reference at the newest
  /// target sample's time. std::nullopt when there is no target sample yet or the numbers
  /// are bad: the caller brakes. Never throws, never allocates.
  std::optional<FollowerStep> step(const Posture& own) noexcept;
  /// The same against the reference at time `now`, predicting the target's path past its
  /// newest sample (PathHistory::reference(spacing, now)).
  std::optional<FollowerStep> step(const Posture& own, double now) noexcept;

  const Tracker& tracker() const noexcept { return tracker_; }
  const Spacing& spacing() const noexcept { return spacing_; }
  const PathHistory& history() const noexcept { return history_; }

 private:
  std::optional<FollowerStep> step_to(const Posture& own, const std::optional<Reference>& ref) noexcept;

  Tracker tracker_;
  Spacing spacing_;
  PathHistory history_;
};

}  // namespace twr::core
