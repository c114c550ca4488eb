#pragma once
// Command-line flags that choose a tracker, shared by every program that runs one.

#include <CLI/CLI.hpp>
#include <limits>
#include <optional>
#include <string>

#include "core/controllers.hpp"
#include "core/defaults.hpp"

namespace twr::cli {

/// Values of the controller flags, as parsed.
struct ControllerFlags {
  std::string controller = "2c";
  std::optional<double> tau, zeta, omega_n, u_design;  // custom LAS
  std::optional<double> c0, c1, c2;                    // custom GAS
  std::string schedule = "fixed";
  double u_floor = 0.2;
  double max_wheel_speed = std::numeric_limits<double>::infinity();
  double track_width = core::kDefaultTrackWidth;
};

/// Adds --controller, --tau, --zeta, --omega-n, --u-design, --c0, --c1, --c2, --schedule,
/// --u-floor, --max-wheel-speed and --track-width to `app`, writing into `flags`.
void add_controller_flags(CLI::App& app, ControllerFlags& flags);

/// The spec the flags name: a Table I/II controller, or a custom one when any of the
/// explicit gain flags is given (missing ones default to that of the named controller, or
/// to 2c / 3c for the other law). Throws std::invalid_argument naming flag and value.
core::ControllerSpec controller_spec(const ControllerFlags& flags);
core::TrackerOptions tracker_options(const ControllerFlags& flags);

}  // namespace twr::cli
