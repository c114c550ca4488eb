#pragma once
// The world's physics, shared by the offline runner and the live world process: every
// robot integrated with eq. (1) under its last command (zero-order hold) and wheel limits.

#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <vector>

#include "core/defaults.hpp"
#include "core/envelope.hpp"
#include "core/posture.hpp"
#include "core/unicycle.hpp"

namespace twr::sim {

/// Physical limits of one robot's drive. Infinite values mean "no limit" (the paper).
struct WheelLimits {
  double max_wheel_speed = std::numeric_limits<double>::infinity();  ///< [m/s], > 0
  double max_wheel_accel = std::numeric_limits<double>::infinity();  ///< [m/s^2], > 0
  double track_width = core::kDefaultTrackWidth;                     ///< [m], > 0

  /// Throws std::invalid_argument naming the field and value.
  void validate() const;
  core::Envelope envelope() const { return {max_wheel_speed, track_width}; }
};

struct RobotBody {
  int id = 0;
  core::Posture start;
  WheelLimits limits;
};

/// One robot as the world sees it at a step.
struct BodyState {
  int id = 0;
  core::Posture pose;
  core::Velocity velocity;  ///< what the wheels did over the last step (0 before the first)
};

class World {
 public:
  /// Throws std::invalid_argument for dt <= 0, duplicate ids, non-finite starts or limits.
  World(std::vector<RobotBody> bodies, double dt);

  /// Advances every robot by dt. commands[i] is for robot i in construction order; an
  /// empty optional holds that robot's previous command (zero-order hold). The command is
  /// first scaled into the wheel-speed envelope, then each wheel's change is clamped to
  /// max_wheel_accel dt. Non-finite commands brake to zero.
  void step(std::span<const std::optional<core::Velocity>> commands);

  std::uint64_t seq() const noexcept { return seq_; }
  /// Simulation time of the current state, seq * dt [s] (a product, never a running sum).
  double time() const noexcept { return static_cast<double>(seq_) * dt_; }
  double dt() const noexcept { return dt_; }
  std::span<const BodyState> states() const noexcept { return states_; }
  std::span<const RobotBody> bodies() const noexcept { return bodies_; }

 private:
  std::vector<RobotBody> bodies_;
  std::vector<BodyState> states_;
  std::vector<core::Velocity> held_;  // last command per robot, before limits
  double dt_;
  std::uint64_t seq_ = 0;
};

/// Applies the envelope and the per-step acceleration limit to `wanted`, starting from the
/// wheels' previous velocity `previous`.
core::Velocity apply_limits(const core::Velocity& wanted, const core::Velocity& previous,
                            const WheelLimits& limits, double dt);

}  // namespace twr::sim
