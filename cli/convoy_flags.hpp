#pragma once
// Command-line flags for a leader's profile and a follower's spacing.

#include <CLI/CLI.hpp>
#include <cstdint>
#include <optional>
#include <string>

#include "core/impairment.hpp"
#include "core/profile.hpp"
#include "core/safety.hpp"
#include "core/spacing.hpp"

namespace twr::cli {

struct ProfileFlags {
  std::string profile = "paper";
  std::string waypoints_file;  ///< YAML: points: [[x, y], ...]
  double speed = 1.0;          ///< [m/s]
  double radius = 3.0;         ///< circle / figure-eight [m]
  double accel = 0.5;          ///< stop-and-go ramps [m/s^2]
  double go_s = 5.0;           ///< stop-and-go [s]
  double stop_s = 3.0;         ///< stop-and-go [s]
  double turn_rate = 1.0;      ///< waypoints [rad/s]
  std::optional<double> start_accel;  ///< speed ramp from rest [m/s^2]
};

/// Adds --profile (paper|circle|figure8|stop-and-go|waypoints), --waypoints FILE, --speed,
/// --radius, --accel, --go-s, --stop-s, --turn-rate, --start-accel.
void add_profile_flags(CLI::App& app, ProfileFlags& flags);

/// The shape the flags name. Throws std::invalid_argument naming the flag and value, or
/// the file, line and field of a bad waypoints file.
core::LeaderProfile::Shape profile_shape(const ProfileFlags& flags);

/// The start ramp: --start-accel, else 0 for the paper (it starts at 1 m/s) and
/// kDefaultStartAccel for the other profiles.
inline constexpr double kDefaultStartAccel = 0.5;  // [m/s^2]
double start_accel(const ProfileFlags& flags);

/// Reads a waypoints YAML file: `points: [[x, y], ...]` (metres).
core::WaypointProfile read_waypoints(const std::string& path);

struct SpacingFlags {
  double gap_s = core::Spacing{}.gap_s;  ///< [s]
  double d0 = core::Spacing{}.d0;        ///< [m]
  std::optional<double> gap_m;           ///< pure distance gap [m]
  std::string policy = "auto";           ///< auto, headway or path-delay
};

/// Adds --gap-s, --d0, --gap-m (which excludes the other two) and --spacing-policy.
void add_spacing_flags(CLI::App& app, SpacingFlags& flags);
core::Spacing spacing(const SpacingFlags& flags);

/// The safety filter's flags (core/safety.hpp).
struct SafetyFlags {
  bool off = false;
  double min_gap = core::SafetyConfig{}.min_gap;            ///< [m]
  double robot_radius = core::SafetyConfig{}.robot_radius;  ///< [m]
  double max_wheel_accel = core::SafetyConfig{}.own_brake;  ///< [m/s^2]
};

/// Adds --no-safety and --safety-gap; with `robot_flags`, also --robot-radius and
/// --max-wheel-accel (a live follower's; twr-sim has its own).
void add_safety_flags(CLI::App& app, SafetyFlags& flags, bool robot_flags);
core::SafetyConfig safety(const SafetyFlags& flags);

struct ImpairmentFlags {
  double delay_s = 0.0;
  double jitter_s = 0.0;
  double loss_pct = 0.0;
  std::uint64_t seed = 1;
  bool compensate = false;
  bool operator==(const ImpairmentFlags&) const = default;
};

/// Adds --delay, --jitter, --loss (percent), --impair-seed and --compensate: what the
/// follower's input links do to its own and its target's states.
void add_impairment_flags(CLI::App& app, ImpairmentFlags& flags);
/// Throws std::invalid_argument naming the flag and value.
core::Impairment impairment(const ImpairmentFlags& flags);

}  // namespace twr::cli
