// The tuning search on a tiny budget: it honours the ROA constraint and the search box.

#include "design/tune.hpp"

#include <gtest/gtest.h>

namespace twr::design {
namespace {

TuneOptions small_options() {
  TuneOptions o;
  o.coarse = 2;
  o.max_evaluations = 14;
  o.roa.reference = ReferenceKind::kPaper;
  o.roa.grid = {1.0, 3, 3};
  o.roa.sim.envelope = {1.5, 0.3};
  o.roa.sim.saturate = true;
  o.jobs = 2;
  return o;
}

TEST(Tune, TheBestMeetsTheConstraintStaysInTheBoxAndBeatsNoCheckedCandidate) {
  TuneOptions o = small_options();
  o.min_roa = 0.5;
  int lines = 0;
  const TuneResult r = tune(o, [&](const std::string&) { ++lines; });
  ASSERT_TRUE(r.best.has_value());
  ASSERT_TRUE(r.best->roa.has_value());
  EXPECT_GE(*r.best->roa, 0.5);
  const auto& p = std::get<core::PoleSpec>(r.best->spec.law);
  EXPECT_GE(p.tau, o.bounds.tau_min * (1 - 1e-12));
  EXPECT_LE(p.tau, o.bounds.tau_max * (1 + 1e-12));
  EXPECT_GE(p.zeta, o.bounds.zeta_min * (1 - 1e-12));
  EXPECT_LE(p.omega_n, o.bounds.omega_max * (1 + 1e-12));
  EXPECT_LE(r.evaluations, o.max_evaluations);
  EXPECT_GT(lines, 2);
  // 2c and 3c are measured on the same grid and scenario for the comparison.
  ASSERT_TRUE(r.las_2c.roa.has_value());
  ASSERT_TRUE(r.gas_3c.roa.has_value());
  EXPECT_GT(r.las_2c.iae, 0.0);
}

TEST(Tune, AnImpossibleConstraintFindsNothing) {
  // ROA >= 1 with a 1.5 m/s wheel limit on a 3 x 3 x 3 grid from psi_e = +-120 deg: the
  // coarse grid's corners, each with the lowest IAE first, all leave some cell unconverged.
  TuneOptions o = small_options();
  o.min_roa = 1.0;
  o.roa.sim.horizon = 0.5;  // too short for any design to settle from 1 m away
  const TuneResult r = tune(o, {});
  EXPECT_FALSE(r.best.has_value());
}

TEST(Tune, BadOptionsAreNamed) {
  TuneOptions o = small_options();
  o.bounds.tau_min = 3.0;  // above tau_max = 2
  try {
    tune(o, {});
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("tau range"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace twr::design
