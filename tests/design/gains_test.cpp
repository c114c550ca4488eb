// twr-design gains in process: Table I as the oracle, dominance, the step response.

#include "design/gains.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/controllers.hpp"

namespace twr::design {
namespace {

TEST(Gains, TableIRowsGiveTheirKAndPoles) {
  // Table I: k11 = 1/tau, k22 = omega_n^2 / u_b = 100, k23 = 2 zeta omega_n = 4 or 14; the
  // second-order poles are -zeta omega_n +- j omega_n sqrt(1 - zeta^2): -2 +- j sqrt(96)
  // and -7 +- j sqrt(51) (the table rounds them to 9.798 and 7).
  struct Row {
    const char* name;
    double k11, k23, re2, im2;
  };
  for (const Row& row :
       {Row{"1a", 1, 4, -2, std::sqrt(96.0)}, Row{"1b", 5, 4, -2, std::sqrt(96.0)},
        Row{"1c", 10, 4, -2, std::sqrt(96.0)}, Row{"2a", 1, 14, -7, std::sqrt(51.0)},
        Row{"2b", 5, 14, -7, std::sqrt(51.0)}, Row{"2c", 10, 14, -7, std::sqrt(51.0)}}) {
    SCOPED_TRACE(row.name);
    const auto spec = std::get<core::PoleSpec>(core::paper_controller(row.name).law);
    const GainsReport r = gains_report(spec);
    EXPECT_NEAR(r.design.gains.k11, row.k11, 1e-12);
    EXPECT_NEAR(r.design.gains.k22, 100.0, 1e-12);
    EXPECT_NEAR(r.design.gains.k23, row.k23, 1e-12);
    EXPECT_NEAR(r.first_order.real(), -row.k11, 1e-9);
    EXPECT_NEAR(r.second_order.real(), row.re2, 1e-9);
    EXPECT_NEAR(r.second_order.imag(), row.im2, 1e-9);
  }
}

TEST(Gains, DominanceIsThePartNearestTheImaginaryAxis) {
  // Section III: the dominant poles are those closest to the imaginary axis. 1a: -1 against
  // -2 +- j9.8, first order, 2x; 1c: -2 against -10, second order, 5x; 2b: -5 against -7,
  // first order, 1.4x (the paper counts 2b with the second-order designs by its tau only).
  const auto report = [](const char* name) {
    return gains_report(std::get<core::PoleSpec>(core::paper_controller(name).law));
  };
  EXPECT_EQ(report("1a").dominant, DominantPart::kFirstOrder);
  EXPECT_NEAR(report("1a").ratio, 2.0, 1e-9);
  EXPECT_EQ(report("1c").dominant, DominantPart::kSecondOrder);
  EXPECT_NEAR(report("1c").ratio, 5.0, 1e-9);
  EXPECT_EQ(report("2b").dominant, DominantPart::kFirstOrder);
  EXPECT_NEAR(report("2b").ratio, 1.4, 1e-9);
  // tau = 1 / (zeta omega_n): both parts at -7.
  EXPECT_EQ(gains_report({1.0 / 7.0, 0.7, 10.0, 1.0}).dominant, DominantPart::kNeither);
}

TEST(Gains, TextShowsKPolesAndTheCriteria) {
  const std::string text = gains_text(gains_report({1.0, 0.2, 10.0, 1.0}));  // 1a
  for (const char* needle :
       {"[          1          0          0 ]", "[          0        100          4 ]",
        "-2 + j9.79796", "-2 - j9.79796", "-1", "dominant: the first-order part",
        "k11 = 1 > 0: holds", "u_b k22 = 100 > 0: holds"}) {
    EXPECT_NE(text.find(needle), std::string::npos) << needle << "\n" << text;
  }
}

TEST(Gains, ACriterionThatFailsIsNamed) {
  try {
    gains_report({-0.5, 0.7, 10.0, 1.0});
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("criterion (30) k11 > 0 fails: k11 = -2"),
              std::string::npos)
        << e.what();
  }
}

TEST(Gains, StepResponseOfTheLinearisedLoop) {
  // 2c: the x step is 1 - e^{-10 t}: 2 % at ln(50) / 10 = 0.391 s. The y step is a
  // standard second-order step, zeta = 0.7: overshoot e^{-pi zeta / sqrt(1 - zeta^2)} =
  // 4.6 %.
  const GainsReport r = gains_report({0.1, 0.7, 10.0, 1.0});
  const StepResponse s = step_response(r, 2.0, 0.0005);
  EXPECT_NEAR(s.settle_x, std::log(50.0) / 10.0, 1e-3);
  EXPECT_NEAR(s.overshoot_y, std::exp(-core::kPi * 0.7 / std::sqrt(1.0 - 0.49)), 1e-4);
  EXPECT_NEAR(s.x_step.back(), 1.0, 1e-6);
  EXPECT_NEAR(s.y_step.back(), 1.0, 1e-6);
  EXPECT_NEAR(s.psi.front(), 0.0, 1e-12);
}

}  // namespace
}  // namespace twr::design
