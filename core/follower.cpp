#include "core/follower.hpp"

namespace twr::core {

Follower::Follower(Tracker tracker, Spacing spacing, std::size_t history_capacity)
    : tracker_(std::move(tracker)), spacing_(spacing), history_(history_capacity) {
  spacing_.validate();
}

bool Follower::observe_target(const TargetSample& sample) noexcept {
  if (!history_.push(sample)) return false;
  history_.prune(spacing_);
  return true;
}

std::optional<FollowerStep> Follower::step(const Posture& own) noexcept {
  return step_to(own, history_.reference(spacing_));
}

std::optional<FollowerStep> Follower::step(const Posture& own, double now) noexcept {
  return step_to(own, history_.reference(spacing_, now));
}

std::optional<FollowerStep> Follower::step_to(const Posture& own,
                                              const std::optional<Reference>& ref) noexcept {
  if (!ref || !is_finite(own)) return std::nullopt;
  const PostureError e = body_frame_error(own, ref->pose);
  const std::optional<Velocity> cmd = tracker_.command(e, ref->velocity);
  if (!cmd) return std::nullopt;
  return FollowerStep{*cmd, e, *ref};
}

}  // namespace twr::core
