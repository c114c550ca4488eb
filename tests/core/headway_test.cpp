#include "core/headway.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace twr::core {
namespace {

// A target on the x axis at speed u(t), sampled every dt; the reference advanced alongside.
struct Drive {
  HeadwayReference ref;
  double s_target = 0.0;
  double t = 0.0;
  void run(double duration, double dt, const auto& speed) {
    for (double end = t + duration; t < end - 1e-12;) {
      const double u = speed(t);
      t += dt;
      s_target += u * dt;
      ref.advance(s_target, u, t);
    }
  }
};

TEST(HeadwayReference, SettlesAtTheHeadwayGapAndTheTargetsSpeed) {
  Drive d{HeadwayReference(0.5, 0.5, {})};
  d.ref.start(0.0, 0.5, 0.0);
  d.run(20.0, 0.01, [](double) { return 1.0; });
  EXPECT_NEAR(d.ref.speed(), 1.0, 1e-6);
  EXPECT_NEAR(d.s_target - d.ref.position(), 0.5 + 0.5 * 1.0, 1e-5);
}

TEST(HeadwayReference, StopsD0BehindAStoppedTargetAndNeverNearer) {
  Drive d{HeadwayReference(1.0, 0.5, {})};
  d.ref.start(0.0, 0.5, 0.0);
  double nearest = 1e9;
  for (int i = 0; i < 2000; ++i) {
    d.run(0.01, 0.01, [](double t) { return t < 5.0 ? 1.0 : 0.0; });
    nearest = std::min(nearest, d.s_target - d.ref.position());
  }
  EXPECT_GE(nearest, 0.5 - 1e-12);
  EXPECT_NEAR(d.s_target - d.ref.position(), 0.5, 1e-3);  // a constant-rate stop, then standstill
  EXPECT_NEAR(d.ref.speed(), 0.0, 1e-4);
}

TEST(HeadwayReference, SpeedIsTheTargetsThroughAFirstOrderLowPass) {
  // u_T = 1 + 0.2 sin(w t): the reference's speed oscillates with gain 1 / sqrt(1 + h^2 w^2).
  const double h = 0.5, w = 2.0;
  Drive d{HeadwayReference(h, 0.5, {})};
  d.ref.start(0.0, 0.5 + h, 0.0);
  d.run(30.0, 0.001, [&](double t) { return 1.0 + 0.2 * std::sin(w * t); });
  double lo = 1e9, hi = -1e9;
  for (int i = 0; i < 5000; ++i) {
    d.run(0.001, 0.001, [&](double t) { return 1.0 + 0.2 * std::sin(w * t); });
    lo = std::min(lo, d.ref.speed());
    hi = std::max(hi, d.ref.speed());
  }
  EXPECT_NEAR(0.5 * (hi - lo) / 0.2, 1.0 / std::sqrt(1.0 + h * h * w * w), 2e-3);
}

TEST(HeadwayReference, RespectsTheDrivesLimits) {
  Drive d{HeadwayReference(0.5, 0.5, {0.8, 1.0})};
  d.ref.start(0.0, 5.0, 0.0);  // far behind: it catches up, at most 0.8 m/s, 1 m/s^2
  double last_v = 0.0, worst_a = 0.0;
  for (int i = 0; i < 1000; ++i) {
    d.run(0.01, 0.01, [](double) { return 1.0; });
    worst_a = std::max(worst_a, std::abs(d.ref.speed() - last_v) / 0.01);
    last_v = d.ref.speed();
    EXPECT_LE(d.ref.speed(), 0.8);
  }
  EXPECT_LE(worst_a, 1.0 + 1e-9);
}

TEST(HeadwayReference, LawIsTheCthForm) {
  // a = (u_T - v + delta / h) / h with delta = gap - d0 - h v.
  EXPECT_DOUBLE_EQ(HeadwayReference::law(0.5, 0.5, 1.0, 1.0, 1.0), 0.0);
  EXPECT_DOUBLE_EQ(HeadwayReference::law(0.5, 0.5, 1.5, 1.0, 1.0), (0.5 / 0.5) / 0.5);
}

TEST(StringStability, LinkGainIsBelowOneAboveTheBound) {
  const double k = 10.0, tau = 0.01;
  const double h_min = min_string_stable_headway(k, tau);
  // The low-frequency limit sqrt(2 tau / k) is necessary; the full sweep is no smaller.
  EXPECT_GE(h_min, std::sqrt(2.0 * tau / k) * (1 - 1e-3));
  EXPECT_LT(h_min, 0.2);
  for (double w = 0.01; w < 100.0; w *= 1.1) {
    EXPECT_LE(headway_link_gain_sq(h_min * 1.01, k, tau, w), 1.0 + 1e-9) << "w " << w;
  }
  bool above = false;
  for (double w = 0.01; w < 100.0; w *= 1.01)
    above |= headway_link_gain_sq(h_min * 0.9, k, tau, w) > 1.0;
  EXPECT_TRUE(above);
}

TEST(StringStability, MoreDelayOrLessGainNeedsMoreHeadway) {
  EXPECT_LT(min_string_stable_headway(10.0, 0.01), min_string_stable_headway(10.0, 0.11));
  EXPECT_LT(min_string_stable_headway(10.0, 0.11), min_string_stable_headway(1.0, 0.11));
  EXPECT_TRUE(std::isinf(min_string_stable_headway(10.0, 0.2)));  // k tau >= pi / 2
}

TEST(SpacingReference, PathDelayIsThePathHistorysReference) {
  const Spacing sp{1.0, 0.5, SpacingPolicy::kPathDelay};
  SpacingReference ref(sp, {}, 64);
  PathHistory h(64);
  for (int k = 0; k <= 300; ++k) {
    const TargetSample s{0.01 * k, {0.01 * k, 0.0, 0.0}, {1.0, 0.0}};
    ref.observe(s);
    h.push(s);
    h.prune(sp);
    const auto a = ref.at({});
    const auto b = h.reference(sp);
    ASSERT_TRUE(a && b);
    EXPECT_EQ(a->pose.x, b->pose.x);
    EXPECT_EQ(a->velocity.u, b->velocity.u);
  }
}

TEST(SpacingReference, AutoPicksHeadwayForAPositiveGapAndPathDelayOtherwise) {
  EXPECT_EQ((Spacing{0.5, 0.5}.resolved()), SpacingPolicy::kHeadway);
  EXPECT_EQ((Spacing{0.0, 0.0}.resolved()), SpacingPolicy::kPathDelay);
  EXPECT_TRUE((Spacing{0.0, 0.0}.onto_target()));
  EXPECT_EQ(Spacing::distance(1.0).resolved(), SpacingPolicy::kPathDelay);
  EXPECT_THROW((Spacing{0.0, 0.5, SpacingPolicy::kHeadway}.validate()), std::invalid_argument);
  EXPECT_THROW(parse_spacing_policy("cth"), std::invalid_argument);
  EXPECT_EQ(parse_spacing_policy("path-delay"), SpacingPolicy::kPathDelay);
}

TEST(SpacingReference, HeadwayStartsAtTheFollowersOwnDistanceAndFollowsThePath) {
  // Target at rest at the origin heading +x; the follower 2 m behind: the reference starts
  // at the follower, not d0 behind the target.
  SpacingReference ref({0.5, 0.5}, {}, 1024);
  ref.observe({0.0, {0.0, 0.0, 0.0}, {0.0, 0.0}});
  const auto r = ref.at({-2.0, 0.0, 0.0});
  ASSERT_TRUE(r);
  EXPECT_NEAR(r->pose.x, -2.0, 1e-12);
  EXPECT_NEAR(r->path_gap, 2.0, 1e-12);
  EXPECT_EQ(r->velocity.u, 0.0);
}

}  // namespace
}  // namespace twr::core
