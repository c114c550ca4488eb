// ROA sweeps: the grid, the GAS self-check, determinism across thread counts.

#include "design/roa.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace twr::design {
namespace {

RoaProblem problem(const std::string& controller, ReferenceKind ref, Grid grid) {
  RoaProblem p;
  p.controller = core::paper_controller(controller);
  p.reference = ref;
  p.grid = grid;
  return p;
}

TEST(RoaGrid, CellCentresIndexAndNearestLayer) {
  // R = 1, n = 4: x at -1 + 2 (i + 1/2) / 4 = -0.75, -0.25, 0.25, 0.75. n_psi = 3: psi at
  // -pi + 2 pi (k + 1/2) / 3 = -2 pi / 3, 0, 2 pi / 3 (never +-pi).
  const Grid g{1.0, 4, 3};
  EXPECT_EQ(g.cells(), 48u);
  EXPECT_NEAR(g.x(0), -0.75, 1e-12);
  EXPECT_NEAR(g.x(3), 0.75, 1e-12);
  EXPECT_NEAR(g.psi(1), 0.0, 1e-12);
  EXPECT_NEAR(g.psi(2), 2.0 * core::kPi / 3.0, 1e-12);
  const core::PostureError e = g.error(g.index(1, 2, 0));
  EXPECT_NEAR(e.x_e, -0.25, 1e-12);
  EXPECT_NEAR(e.y_e, 0.25, 1e-12);
  EXPECT_NEAR(e.psi_e, -2.0 * core::kPi / 3.0, 1e-12);
  EXPECT_EQ(g.nearest_psi(core::kPi), 2);
  EXPECT_EQ(g.nearest_psi(0.1), 1);
  EXPECT_THROW((Grid{0.0, 3, 3}.validate()), std::invalid_argument);
  EXPECT_THROW((Grid{1.0, 0, 3}.validate()), std::invalid_argument);
}

TEST(Roa, UnsaturatedGasConvergesOnEveryCell) {
  // The self-check: eq. (34)'s Lyapunov function makes 3c converge from anywhere but the
  // second equilibrium (0, 0, pi), which a cell-centred grid never samples.
  const Grid grid{2.0, 5, 6};
  for (auto ref : {ReferenceKind::kStraight, ReferenceKind::kTurn, ReferenceKind::kPaper}) {
    const RoaResult r = sweep_roa(problem("3c", ref, grid), 2);
    EXPECT_EQ(r.converged, grid.cells()) << reference_name(ref);
    EXPECT_EQ(r.no_command, 0u);
    EXPECT_EQ(r.saturated, 0u);  // no envelope given
  }
}

TEST(Roa, TheResultDoesNotDependOnTheNumberOfThreads) {
  const Grid grid{2.0, 5, 4};
  RoaProblem p = problem("2c", ReferenceKind::kPaper, grid);
  p.sim.envelope = {1.5, 0.3};
  p.sim.saturate = true;
  const RoaResult one = sweep_roa(p, 1);
  const RoaResult three = sweep_roa(p, 3);
  ASSERT_EQ(one.cells.size(), three.cells.size());
  for (std::size_t c = 0; c < one.cells.size(); ++c) {
    EXPECT_EQ(one.cells[c].outcome, three.cells[c].outcome) << c;
    EXPECT_EQ(one.cells[c].saturated, three.cells[c].saturated) << c;
    // Same arithmetic in the same order: bit for bit, NaN for NaN.
    EXPECT_TRUE(one.cells[c].settle_time == three.cells[c].settle_time ||
                (std::isnan(one.cells[c].settle_time) && std::isnan(three.cells[c].settle_time)))
        << c;
  }
  EXPECT_EQ(one.converged, three.converged);
}

TEST(Roa, ProgressReachesTheTotal) {
  std::size_t last = 0, total = 0;
  sweep_roa(problem("3c", ReferenceKind::kStraight, Grid{1.0, 3, 3}), 2,
            [&](std::size_t done, std::size_t all) {
              EXPECT_GE(done, last);
              last = done;
              total = all;
            });
  EXPECT_EQ(total, 27u);
  EXPECT_EQ(last, 27u);
}

TEST(Roa, BadProblemsAreNamed) {
  RoaProblem p = problem("2c", ReferenceKind::kStraight, Grid{1.0, 3, 3});
  p.sim.band = 0.0;
  try {
    sweep_roa(p, 1);
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("band"), std::string::npos) << e.what();
  }
  EXPECT_THROW(sweep_roa(problem("2c", ReferenceKind::kStraight, Grid{1.0, 3, 3}), 0),
               std::invalid_argument);
}

}  // namespace
}  // namespace twr::design
