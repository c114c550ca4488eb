#pragma once
// One follower's control step, the same in the offline runner and the live process:
// target history -> reference (spacing) -> body-frame error (eq. 8) -> tracker -> command.

#include <optional>

#include "core/controllers.hpp"
#include "core/headway.hpp"

namespace twr::core {

struct FollowerStep {
  Velocity command;
  PostureError error;  ///< to the reference, eq. (8)
  Reference reference;
  bool safety_bound = false;  ///< the safety filter changed the command (DelayedFollower)
};

class Follower {
 public:
  /// Throws std::invalid_argument for a bad spacing or history capacity.
  /// The history holds 16384 samples by default (0.9 MB): a 1 s gap at up to 8 kHz, or the
  /// d0 term behind a target creeping at 0.05 m/s at 1 kHz; resting runs take two samples.
  /// `limits` bound the headway reference's speed and acceleration (the drive's).
  Follower(Tracker tracker, Spacing spacing, DriveLimits limits = {}, std::size_t history_capacity = 1 << 14);

  /// Feeds the target's state (in time order; see PathHistory::push).
  bool observe_target(const TargetSample& sample) noexcept;

  /// Command for the follower at posture `own`, against the reference at the newest
  /// target sample's time. std::nullopt when there is no target sample yet or the numbers
  /// are bad: the caller brakes. Never throws, never allocates.
  std::optional<FollowerStep> step(const Posture& own) noexcept;
  /// The same against the reference at time `now`, predicting the target's path past its
  /// newest sample (PathHistory::reference(spacing, now)).
  std::optional<FollowerStep> step(const Posture& own, double now) noexcept;
  /// The same at time `now` with the target's newest state held (SpacingReference::at_held):
  /// what a follower that does not compensate uses.
  std::optional<FollowerStep> step_held(const Posture& own, double now) noexcept;

  const Tracker& tracker() const noexcept { return tracker_; }
  const Spacing& spacing() const noexcept { return reference_.spacing(); }
  SpacingPolicy policy() const noexcept { return reference_.policy(); }
  const PathHistory& history() const noexcept { return reference_.history(); }

 private:
  std::optional<FollowerStep> step_to(const Posture& own, const std::optional<Reference>& ref) noexcept;

  Tracker tracker_;
  SpacingReference reference_;
};

}  // namespace twr::core
