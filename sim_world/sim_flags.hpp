#pragma once
// twr-sim's flags: the parser setup the program uses (add_sim_flags), and the argv a
// launcher gives it (sim_args), so that the two cannot drift (tests/launch's round trip).

#include <CLI/CLI.hpp>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "cli/controller_flags.hpp"
#include "cli/convoy_flags.hpp"
#include "cli/dds_flags.hpp"
#include "core/defaults.hpp"

namespace twr::sim {

/// --followers' largest value (twr-convoy's followers.count shares it).
inline constexpr int kMaxFollowers = 250;

/// Every twr-sim flag, as parsed.
struct SimFlags {
  bool offline = false;
  bool lockstep = false;
  std::string scenario = "paper";
  std::string robots_file;
  int followers = 1;
  std::optional<double> line_spacing;  // [m]
  double dt = 0.001;
  std::optional<double> duration;
  bool forever = false;
  std::optional<double> max_wheel_accel;
  std::optional<double> robot_radius;
  std::string csv = "-";
  std::string record;
  double start_timeout = 60.0;
  double silence_timeout = 5.0;
  double rate = core::kDefaultWorldRateHz;
  int monitors = 0;
  double cmd_timeout = core::kDefaultCmdTimeoutS;
  double remove_after = 0.0;
  double noise_pos = 0.0;
  double noise_psi = 0.0;
  std::uint64_t seed = 1;
  bool state_batch = false;
  bool dt_given = false;
  cli::DdsFlags dds;
  cli::ControllerFlags controller;
  cli::ProfileFlags profile;
  cli::SpacingFlags spacing;
  cli::SafetyFlags safety;
  cli::ImpairmentFlags impairment;
  bool spacing_given = false;
  bool wheel_speed_given = false;
};

/// Adds every twr-sim flag to `app`, writing into `flags` (the *_given members are set
/// once the parse completes).
void add_sim_flags(CLI::App& app, SimFlags& flags);

/// What a launcher sets of the live world.
struct SimOptions {
  bool lockstep = false;
  double rate = core::kDefaultWorldRateHz;  ///< real time [Hz]
  double dt = 0.001;    ///< lockstep [s]; not passed in real time (twr-sim refuses it there)
  std::string scenario = "paper";
  int followers = 1;
  std::string robots_file;  ///< empty: none
  std::optional<double> duration;
  int monitors = 0;
  std::string record;  ///< empty: none
  bool state_batch = false;  ///< --state-batch
  cli::DdsFlags dds;
  /// --start-timeout and --silence-timeout, passed only where they differ from SimFlags'.
  double start_timeout = SimFlags{}.start_timeout;
  double silence_timeout = SimFlags{}.silence_timeout;
  bool operator==(const SimOptions&) const = default;
};

/// twr-sim's argv for `o` (without the program).
std::vector<std::string> sim_args(const SimOptions& o);
/// The options back from parsed flags (sim_options_of(parse(sim_args(o))) == o).
SimOptions sim_options_of(const SimFlags& f);

}  // namespace twr::sim
