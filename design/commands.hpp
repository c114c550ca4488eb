#pragma once
// The subcommands of twr-design: their flags (CLI11) and what each runs. Each run_* returns
// the exit code; bad input throws std::invalid_argument naming the flag and value.

#include <CLI/CLI.hpp>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "cli/controller_flags.hpp"
#include "core/defaults.hpp"
#include "design/closed_loop.hpp"
#include "design/roa.hpp"

namespace twr::design {

/// Default wheel speed limit of twr-design [m/s]: twr-sim's default for its robots.
inline constexpr double kDefaultWheelSpeed = core::kDefaultWheelSpeed;

/// A CLI11 check: a finite number > 0 ("must be finite and > 0 (got -1)").
const CLI::Validator& positive();

/// Grid and simulation flags shared by roa and tune.
struct SweepFlags {
  std::vector<std::string> references;
  double radius = 2.0;
  int n_xy = 21;
  int n_psi = 25;
  double dt = 0.001;
  double horizon = 6.0;
  double band = 0.01;
  std::string saturate = "off";
  int jobs = default_jobs();
  bool json = false;
  bool progress = false;
};

/// Adds --reference --radius --n-xy --n-psi --dt --horizon --band --saturate --jobs --json,
/// and --progress when `progress_flag`.
void add_sweep_flags(CLI::App& app, SweepFlags& flags, bool progress_flag = true);
/// The grid and simulation options the flags give, with `envelope` for saturation.
Grid sweep_grid(const SweepFlags& flags);
SimOptions sweep_sim(const SweepFlags& flags, const core::Envelope& envelope);

struct RoaFlags {
  cli::ControllerFlags controller;
  std::vector<std::string> compare;
  SweepFlags sweep;
  std::optional<std::string> png_dir;
  std::vector<double> slices_deg{-120, -60, 0, 60, 120, 180};
};
CLI::App* add_roa_command(CLI::App& app, RoaFlags& flags);
int run_roa(const RoaFlags& flags);

struct GainsFlags {
  double tau = 0.1, zeta = 0.7, omega_n = 10.0, u_b = 1.0;  // 2c
  std::optional<std::string> plot_dir;
  double t_end = 0.0;  // 0: six times the slowest time constant
  bool json = false;
};
CLI::App* add_gains_command(CLI::App& app, GainsFlags& flags);
int run_gains(const GainsFlags& flags);

struct TuneFlags {
  SweepFlags sweep;
  std::vector<double> tau_range{0.02, 2.0}, zeta_range{0.2, 2.0}, omega_range{1.0, 30.0};
  double u_b = 1.0;
  double min_roa = 0.9;
  int coarse = 4;
  int max_evaluations = 150;
  double max_wheel_speed = kDefaultWheelSpeed;
  double track_width = core::kDefaultTrackWidth;
};
CLI::App* add_tune_command(CLI::App& app, TuneFlags& flags);
int run_tune(const TuneFlags& flags);

}  // namespace twr::design
