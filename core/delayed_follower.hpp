#pragma once
// A follower whose inputs (its own state and its target's) come through impaired links
// (core/impairment.hpp), optionally compensating by kinematic prediction.
//
// Every step uses the newest own state and every target state the links have delivered
// by then. Without compensation the follower acts on them as they are: a step with nothing
// new delivered repeats the last command (a held command). With compensation the own
// posture is predicted forward over its sample age by eq. (1) with the commands this
// follower has sent since that state (each from the time it was sent: a Smith predictor
// with the unicycle as its model), and the reference is taken at the target sample's time
// plus its age, with the target's path extended by eq. (1) with its velocity held. With no impairment and no compensation this is
// exactly core::Follower, but for the safety filter (core/safety.hpp), which has the last
// word on every command: it works on the own posture predicted over its age (whether or not
// the tracker compensates) and the target's newest state. It is off when the reference is
// the target itself (Spacing::onto_target(): the paper's point robots).

#include <cstdint>
#include <deque>
#include <optional>

#include "core/follower.hpp"
#include "core/impairment.hpp"
#include "core/safety.hpp"

namespace twr::core {

/// What the links did so far.
struct LinkStats {
  std::uint64_t own_dropped = 0, target_dropped = 0;
  std::uint64_t held_steps = 0;  ///< steps with no new own state delivered
  double own_age = 0.0;          ///< age of the own state the last step used [s]
  double target_age = 0.0;       ///< age of the newest target state at the last step [s]
  std::uint64_t safety_binds = 0;  ///< steps whose command the safety filter changed
};

class DelayedFollower {
 public:
  /// Throws std::invalid_argument for a bad impairment (and as core::Follower does).
  DelayedFollower(Follower follower, const Impairment& impairment, bool compensate, SafetyConfig safety = {});

  /// A state of the follower itself (or of its target) reached the process at `arrived`,
  /// sent at `stamp`, both on the link's clock axis (sim time in lockstep).
  void receive_own(const TargetSample& state, double stamp, double arrived);
  void receive_target(const TargetSample& state, double stamp, double arrived);

  /// Delivers what the links hold for `now`, then steps the follower (see the file
  /// comment). std::nullopt before the first own and target state, or on bad numbers.
  std::optional<FollowerStep> step(double now) noexcept;

  const Follower& follower() const noexcept { return follower_; }
  bool compensating() const noexcept { return compensate_; }
  const SafetyConfig& safety() const noexcept { return safety_; }
  const LinkStats& stats() const noexcept { return stats_; }

 private:
  struct Stamped {
    TargetSample state;
    double stamp;
  };
  Follower follower_;
  bool compensate_;
  SafetyConfig safety_;
  std::optional<double> last_now_;
  double period_ = 0.0;  // between the last two steps [s]
  DelayLine<Stamped> own_line_, target_line_;
  struct Sent {
    double at;
    Velocity command;
  };
  // The own posture at `now`, from the own state and the commands sent since.
  Posture predict_own(double now);

  std::optional<Stamped> own_, target_;
  std::optional<FollowerStep> last_;  // before the safety filter
  std::deque<Sent> sent_;  // commands sent since the own state in use, oldest first
  bool fresh_own_ = false;
  LinkStats stats_;
};

}  // namespace twr::core
