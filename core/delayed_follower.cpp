#include "core/delayed_follower.hpp"

#include <algorithm>
#include <cmath>

namespace twr::core {
namespace {
// Separate random streams for the two links of one follower.
constexpr std::uint64_t kOwnStream = 1, kTargetStream = 2;

Impairment validated(const Impairment& impairment) {
  impairment.validate();
  return impairment;
}

SafetyConfig validated(SafetyConfig safety, const Spacing& spacing) {
  safety.validate();
  if (spacing.onto_target()) safety.enabled = false;
  return safety;
}
}  // namespace

DelayedFollower::DelayedFollower(Follower follower, const Impairment& impairment, bool compensate,
                                 SafetyConfig safety)
    : follower_(std::move(follower)),
      compensate_(compensate),
      safety_(validated(safety, follower_.spacing())),
      own_line_(validated(impairment), kOwnStream),
      target_line_(impairment, kTargetStream) {}

void DelayedFollower::receive_own(const TargetSample& state, double stamp, double arrived) {
  if (!own_line_.offer({state, stamp}, arrived)) ++stats_.own_dropped;
}

void DelayedFollower::receive_target(const TargetSample& state, double stamp, double arrived) {
  if (!target_line_.offer({state, stamp}, arrived)) ++stats_.target_dropped;
}

std::optional<FollowerStep> DelayedFollower::step(double now) noexcept {
  fresh_own_ = false;
  own_line_.release(now, [this](const Stamped& s) {
    // Jitter can deliver out of order; a keep-last reader keeps only the newer.
    if (!own_ || s.state.t > own_->state.t) {
      own_ = s;
      fresh_own_ = true;
    }
  });
  target_line_.release(now, [this](const Stamped& s) {
    if (follower_.observe_target(s.state)) target_ = s;
  });
  if (own_ && !fresh_own_) ++stats_.held_steps;
  if (last_now_ && now > *last_now_) period_ = now - *last_now_;
  last_now_ = now;
  if (!own_ || !target_) return std::nullopt;
  stats_.own_age = now - own_->stamp;
  stats_.target_age = now - target_->stamp;
  // Eq. (1) forward by the measured ages: the own posture, and the target's path up to
  // the time it has reached by now.
  while (!sent_.empty() && sent_.front().at < own_->stamp) sent_.pop_front();  // acted before it
  const bool predict = compensate_ || (safety_.enabled && stats_.own_age > 0.0);
  const Posture own_now = predict ? predict_own(now) : own_->state.pose;
  // Without compensation a step with no new own state holds the last command (its errors
  // and reference too): acting again on the same stale posture against a reference that has
  // moved on would only add a kick.
  std::optional<FollowerStep> out;
  if (compensate_) {
    out = follower_.step(own_now, target_->state.t + stats_.target_age);
  } else if (!fresh_own_ && last_) {
    out = last_;
  } else {
    // On the samples' time axis (sim time): the target's sample time plus its age.
    out = follower_.step_held(own_->state.pose, target_->state.t + stats_.target_age);
  }
  last_ = out;
  if (out && safety_.enabled) {
    // Response: the step this command holds for, plus the own state's age (the prediction
    // replays commands, which a braking robot may still be above).
    const SafetyInput in{own_now, target_->state.pose, target_->state.velocity.u, period_ + stats_.own_age, period_};
    const SafetyOutput filtered = safety_filter(out->command, in, safety_);
    out->command = filtered.command;
    out->safety_bound = filtered.bound;
    if (filtered.bound) ++stats_.safety_binds;
  }
  if (compensate_ || safety_.enabled) sent_.push_back({now, out ? out->command : Velocity{}});  // no command: the world brakes
  return out;
}

Posture DelayedFollower::predict_own(double now) {
  const double since = own_->stamp;
  Posture pose = own_->state.pose;
  Velocity v = own_->state.velocity;  // in force until the first command sent since
  double t = since;
  for (const Sent& c : sent_) {
    pose = predict(pose, v, c.at - t);
    t = std::max(t, c.at);
    v = c.command;
  }
  return predict(pose, v, now - t);
}

}  // namespace twr::core
