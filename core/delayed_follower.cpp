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
}  // namespace

DelayedFollower::DelayedFollower(Follower follower, const Impairment& impairment, bool compensate)
    : follower_(std::move(follower)),
      compensate_(compensate),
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
  if (!own_ || !target_) return std::nullopt;
  stats_.own_age = now - own_->stamp;
  stats_.target_age = now - target_->stamp;
  if (!compensate_) return follower_.step(own_->state.pose);
  // Eq. (1) forward by the measured ages: the own posture, and the target's path up to
  // the time it has reached by now.
  auto out = follower_.step(predict_own(now), target_->state.t + stats_.target_age);
  sent_.push_back({now, out ? out->command : Velocity{}});  // no command: the world brakes
  return out;
}

Posture DelayedFollower::predict_own(double now) {
  const double since = own_->stamp;
  while (!sent_.empty() && sent_.front().at < since) sent_.pop_front();  // acted before it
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
