#include "core/pole_design.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "core/controllers.hpp"

namespace twr::core {
namespace {

using ::testing::HasSubstr;

struct TableRow {
  const char* name;
  double k11, k22, k23;
  double pole1;         // real first-order pole
  double re23, im23;    // second-order pair re +- j im
};

// Table I with the exact poles: -zeta omega_n +- j omega_n sqrt(1 - zeta^2), eq. (28).
//   zeta = 0.2: -2 +- j 10 sqrt(0.96) = -2 +- j sqrt(96) = -2 +- j 9.79796
//   zeta = 0.7: -7 +- j 10 sqrt(0.51) = -7 +- j sqrt(51) = -7 +- j 7.14143
// k11 = 1/tau; k22 = omega_n^2 / u_b = 100 / 1; k23 = 2 zeta omega_n = 4 or 14.
const TableRow kTableI[] = {
    {"1a", 1, 100, 4, -1, -2, 9.797959}, {"1b", 5, 100, 4, -5, -2, 9.797959},
    {"1c", 10, 100, 4, -10, -2, 9.797959}, {"2a", 1, 100, 14, -1, -7, 7.141428},
    {"2b", 5, 100, 14, -5, -7, 7.141428}, {"2c", 10, 100, 14, -10, -7, 7.141428},
};

TEST(DesignLasGains, ReproducesTableI) {
  for (const TableRow& row : kTableI) {
    SCOPED_TRACE(row.name);
    const LasDesign d = design_las_gains(std::get<PoleSpec>(paper_controller(row.name).law));
    EXPECT_NEAR(d.gains.k11, row.k11, 1e-12);
    EXPECT_NEAR(d.gains.k22, row.k22, 1e-12);
    EXPECT_NEAR(d.gains.k23, row.k23, 1e-12);

    // Find the real pole and the upper pair member, whatever the order.
    int real = -1, upper = -1;
    for (int i = 0; i < 3; ++i) {
      if (std::abs(d.poles[i].imag()) < 1e-9) real = i;
      if (d.poles[i].imag() > 1e-9) upper = i;
    }
    ASSERT_GE(real, 0);
    ASSERT_GE(upper, 0);
    EXPECT_NEAR(d.poles[real].real(), row.pole1, 1e-3);
    EXPECT_NEAR(d.poles[upper].real(), row.re23, 1e-3);
    EXPECT_NEAR(d.poles[upper].imag(), row.im23, 1e-3);
  }
}

TEST(DesignLasGains, OrdersPolesDominantFirst) {
  // 1a: -1 is closest to the imaginary axis (first-order dominance).
  const LasDesign a = design_las_gains({1.0, 0.2, 10.0, 1.0});
  EXPECT_NEAR(a.poles[0].real(), -1.0, 1e-9);
  // 2c: the pair at -7 dominates the real pole at -10.
  const LasDesign c = design_las_gains({0.1, 0.7, 10.0, 1.0});
  EXPECT_NEAR(c.poles[0].real(), -7.0, 1e-9);
  EXPECT_GT(c.poles[0].imag(), 0.0);
  EXPECT_NEAR(c.poles[2].real(), -10.0, 1e-9);
}

TEST(ClosedLoopPoles, ComeFromTheFullMatrixNotTheFormula) {
  // With r_a != 0, G has the r_a coupling of eq. (13) and the eigenvalues move away from
  // the factored eq. (24). det(lambda I - Gcl) for Gcl = [[-k11, r, 0], [-r, 0, u], [0, -k22,
  // -k23]] at k11 = 1, k22 = 1, k23 = 2, u = 1, r = 1 expands to
  //   lambda^3 + 3 lambda^2 + 4 lambda + 3 = 0,
  // whose real root is -1.6823 (check: -4.7613 + 8.4906 - 6.7293 + 3 = 0.0000).
  const Eigen::Vector3cd p = closed_loop_poles({1.0, 1.0, 2.0}, 1.0, 1.0);
  int real = -1;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(p[i].imag()) < 1e-9) real = i;
  }
  ASSERT_GE(real, 0);
  EXPECT_NEAR(p[real].real(), -1.6823, 1e-3);
  // Product of the roots is -3 (minus the constant term).
  const std::complex<double> product = p[0] * p[1] * p[2];
  EXPECT_NEAR(product.real(), -3.0, 1e-9);
}

TEST(ClosedLoopMatrix, MatchesEq22AtZeroYawRate) {
  const Eigen::Matrix3d g = closed_loop_matrix({5.0, 100.0, 14.0}, 1.0);
  Eigen::Matrix3d expected;
  expected << -5, 0, 0,  //
      0, 0, 1,           //
      0, -100, -14;
  EXPECT_TRUE(g.isApprox(expected, 1e-15)) << g;
}

TEST(DesignLasGains, NegativeDesignSpeedFlipsK22SoCriterion30Holds) {
  // Reversing at u_b = -1: k22 = 100 / -1 = -100, u_b k22 = 100 > 0.
  const LasDesign d = design_las_gains({0.1, 0.7, 10.0, -1.0});
  EXPECT_NEAR(d.gains.k22, -100.0, 1e-12);
  EXPECT_LT(d.poles[0].real(), 0.0);
}

TEST(DesignLasGains, RejectsEachViolationOfCriterion30ByName) {
  struct Case {
    PoleSpec spec;
    const char* needle;
  };
  const Case cases[] = {
      {{-1.0, 0.7, 10.0, 1.0}, "k11 > 0 fails: k11 = -1"},
      {{0.1, 0.0, 10.0, 1.0}, "k23 > 0 fails: k23 = 0"},
      {{0.1, -0.7, 10.0, 1.0}, "k23 > 0 fails: k23 = -14"},
      {{0.1, 0.7, 0.0, 1.0}, "k23 > 0 fails"},  // 2 zeta omega_n = 0 fails first
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.needle);
    try {
      design_las_gains(c.spec);
      ADD_FAILURE() << "no exception";
    } catch (const std::invalid_argument& e) {
      EXPECT_THAT(e.what(), HasSubstr(c.needle));
      EXPECT_THAT(e.what(), HasSubstr("(30)"));
    }
  }
}

TEST(CheckStabilityCriteria, NamesTheProductCriterion) {
  // Gains designed at u_b = 1 used while reversing: u_b k22 = -1 * 100 < 0.
  try {
    check_stability_criteria({10.0, 100.0, 14.0}, -1.0);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("u_b k22 > 0 fails: u_b = -1, k22 = 100"));
  }
  EXPECT_NO_THROW(check_stability_criteria({10.0, 100.0, 14.0}, 1.0));
}

TEST(DesignLasGains, RejectsZeroDesignSpeedAndNonFiniteFields) {
  EXPECT_THAT([] { design_las_gains({0.1, 0.7, 10.0, 0.0}); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("u_design")));
  EXPECT_THAT([] { design_las_gains({NAN, 0.7, 10.0, 1.0}); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("PoleSpec.tau")));
  EXPECT_THAT([] { design_las_gains({0.0, 0.7, 10.0, 1.0}); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("tau must be > 0")));
}

}  // namespace
}  // namespace twr::core
