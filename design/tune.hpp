#pragma once
// twr-design tune: a search over LAS designs (tau, zeta, omega_n) for the least IAE on the
// paper scenario, subject to a region of attraction of at least a given fraction.

#include <functional>
#include <optional>
#include <string>

#include "design/roa.hpp"

namespace twr::design {

/// The search box; every bound > 0, min <= max. Searched in log space.
struct TuneBounds {
  double tau_min = 0.02, tau_max = 2.0;      ///< [s]
  double zeta_min = 0.2, zeta_max = 2.0;     ///< [-]
  double omega_min = 1.0, omega_max = 30.0;  ///< [rad/s]
};

struct TuneOptions {
  TuneBounds bounds;
  double u_design = 1.0;      ///< design speed of every candidate [m/s], eq. (25)
  int coarse = 4;             ///< log-spaced points per axis of the first, coarse grid, >= 2
  int max_evaluations = 150;  ///< designs simulated on the scenario, coarse grid included
  double min_roa = 0.9;       ///< required converged fraction of the ROA grid, in [0, 1]
  RoaProblem roa;             ///< the ROA check: reference, grid, sim options, tracker options
  int jobs = 1;               ///< threads of each ROA sweep
};

/// One design, measured.
struct Evaluation {
  core::ControllerSpec spec;
  double iae_x = 0.0, iae_y = 0.0, iae_psi = 0.0;  ///< on the paper scenario [m s, m s, rad s]
  double iae = 0.0;  ///< iae_x + iae_y + iae_psi (1 m counted as 1 rad): the objective
  /// Largest of the three errors' settling times into the band (core::settling_time) [s];
  /// NaN when one never settles within 2 pi s.
  double settle = 0.0;
  bool scenario_saturated = false;  ///< the scenario's command left the envelope at some step
  std::optional<double> roa;        ///< converged fraction of the ROA grid, when swept
};

/// `spec` on the paper scenario (section IV: B from (0, 0, 0) on eq. (32), A from
/// (-0.5, 1, 90 deg), 2 pi s) with the options' dt, band, envelope and saturation; the ROA
/// sweep too when `with_roa`.
Evaluation evaluate(const core::ControllerSpec& spec, const TuneOptions& options, bool with_roa);

struct TuneResult {
  std::optional<Evaluation> best;  ///< empty when no design in the search met min_roa
  Evaluation las_2c, gas_3c;       ///< the paper's best of each law, measured the same way
  int evaluations = 0;             ///< designs simulated on the scenario
  int roa_sweeps = 0;
};

/// Coarse log grid, then a compass search in log space from its best feasible design
/// (steps halve when no neighbour improves). A candidate's ROA is swept only when its IAE
/// beats the best feasible one so far. `log` gets a line per stage and per improvement.
/// Throws std::invalid_argument naming a bad option and its value.
TuneResult tune(const TuneOptions& options, const std::function<void(const std::string&)>& log);

}  // namespace twr::design
