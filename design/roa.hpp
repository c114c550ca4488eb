#pragma once
// Region of attraction by sweep: a grid of initial errors (x_e, y_e, psi_e), each simulated
// in closed loop (closed_loop.hpp) and classified; the cells are shared out to threads.

#include <cstddef>
#include <functional>
#include <vector>

#include "design/closed_loop.hpp"

namespace twr::design {

/// Cell-centred grid over x_e, y_e in [-radius, radius] and psi_e in [-pi, pi]: cell i of n
/// sits at lo + (hi - lo)(i + 1/2) / n, so every sample stands for the same volume, an odd
/// n puts a sample on 0, and psi_e = +-pi (where the GAS law has a second equilibrium,
/// (0, 0, pi): A on B facing backwards, driving in reverse) is never a sample.
struct Grid {
  double radius = 2.0;  ///< R [m], > 0
  int n_xy = 21;        ///< samples on x_e and on y_e, >= 1
  int n_psi = 25;       ///< samples on psi_e, >= 1

  /// Throws std::invalid_argument naming the field and value.
  void validate() const;
  std::size_t cells() const;
  double x(int i) const;    ///< x_e of column i [m] (y_e uses the same values)
  double psi(int k) const;  ///< psi_e of layer k [rad]
  /// Index of cell (i_x, j_y, k_psi): x fastest, then y, then psi.
  std::size_t index(int i, int j, int k) const;
  /// The error at cell `index`.
  core::PostureError error(std::size_t index) const;
  /// The layer whose psi_e is nearest `psi` [rad].
  int nearest_psi(double psi) const;
};

/// What to sweep.
struct RoaProblem {
  core::ControllerSpec controller;
  core::TrackerOptions tracker;  ///< schedule, u_floor (its envelope is not used)
  ReferenceKind reference = ReferenceKind::kStraight;
  Grid grid;
  SimOptions sim;
};

struct RoaResult {
  Grid grid;
  std::vector<RunResult> cells;  ///< by Grid::index
  std::size_t converged = 0;
  std::size_t saturated = 0;  ///< cells whose command left the envelope
  std::size_t no_command = 0;
  double fraction_converged() const;
  double fraction_saturated() const;
};

/// Called now and then from the calling thread with (cells done, cells in all).
using ProgressFn = std::function<void(std::size_t, std::size_t)>;

/// Simulates every cell with `jobs` threads (>= 1) and classifies it. The result does not
/// depend on `jobs`. Throws std::invalid_argument for a bad problem (controller, grid,
/// options), naming the value.
RoaResult sweep_roa(const RoaProblem& problem, int jobs, const ProgressFn& progress = {});

/// The threads to use by default: std::thread::hardware_concurrency(), at least 1.
int default_jobs();

}  // namespace twr::design
