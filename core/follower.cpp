#include "core/follower.hpp"

namespace twr::core {

Follower::Follower(Tracker tracker, Spacing spacing, DriveLimits limits, std::size_t history_capacity)
    : tracker_(std::move(tracker)), reference_(spacing, limits, history_capacity) {}

bool Follower::observe_target(const TargetSample& sample) noexcept { return reference_.observe(sample); }

std::optional<FollowerStep> Follower::step(const Posture& own) noexcept {
  return step_to(own, is_finite(own) ? reference_.at(own) : std::nullopt);
}

std::optional<FollowerStep> Follower::step(const Posture& own, double now) noexcept {
  return step_to(own, is_finite(own) ? reference_.at(own, now) : std::nullopt);
}

std::optional<FollowerStep> Follower::step_held(const Posture& own, double now) noexcept {
  return step_to(own, is_finite(own) ? reference_.at_held(own, now) : std::nullopt);
}

std::optional<FollowerStep> Follower::step_to(const Posture& own, const std::optional<Reference>& ref) noexcept {
  if (!ref) return std::nullopt;
  const PostureError e = body_frame_error(own, ref->pose);
  const std::optional<Velocity> cmd = tracker_.command(e, ref->velocity);
  if (!cmd) return std::nullopt;
  return FollowerStep{*cmd, e, *ref};
}

}  // namespace twr::core
