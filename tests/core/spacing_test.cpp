#include "core/spacing.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

namespace twr::core {
namespace {

using ::testing::HasSubstr;

// A target driving straight along +x at 1 m/s from x = 0, sampled every 0.1 s up to t_end.
PathHistory straight_history(double t_end, std::size_t capacity = 1024) {
  PathHistory h(capacity);
  for (int k = 0; k * 0.1 <= t_end + 1e-9; ++k) {
    const double t = k * 0.1;
    h.push({t, {t, 0.0, 0.0}, {k == 0 ? 0.0 : 1.0, 0.0}});
  }
  return h;
}

TEST(Spacing, ZeroGapIsTheTargetItself) {
  // gap_s = d0 = 0 (the paper): the reference is the newest sample, velocity included.
  PathHistory h(8);
  h.push({0.0, {0.0, 0.0, 0.0}, {0.0, 0.0}});
  h.push({0.1, {0.1, 0.02, 0.3}, {1.0, 0.5}});
  const auto ref = h.reference({0.0, 0.0});
  ASSERT_TRUE(ref);
  EXPECT_NEAR(ref->pose.x, 0.1, 0.0);
  EXPECT_NEAR(ref->pose.y, 0.02, 0.0);
  EXPECT_NEAR(ref->pose.psi, 0.3, 0.0);
  EXPECT_NEAR(ref->velocity.u, 1.0, 0.0);
  EXPECT_NEAR(ref->velocity.r, 0.5, 0.0);
}

TEST(Spacing, TrailsByTheTimeGapAtSpeed) {
  // At t = 3 the target is at x = 3; gap 1 s: the reference is where it was at t = 2,
  // x = 2, 1 m behind; d0 = 0.5 < 1 so the time term is the smaller.
  const PathHistory h = straight_history(3.0);
  const auto ref = h.reference({1.0, 0.5});
  ASSERT_TRUE(ref);
  EXPECT_TRUE(ref->time_branch);
  EXPECT_NEAR(ref->pose.x, 2.0, 1e-12);
  EXPECT_NEAR(ref->velocity.u, 1.0, 1e-12);
  EXPECT_NEAR(ref->path_gap, 1.0, 1e-12);
}

TEST(Spacing, InterpolatesBetweenSamples) {
  // Gap 0.25 s at t = 3: t = 2.75 lies a half step between samples 2.7 and 2.8 -> x = 2.75.
  const PathHistory h = straight_history(3.0);
  const auto ref = h.reference({0.25, 0.0});
  ASSERT_TRUE(ref);
  EXPECT_NEAR(ref->pose.x, 2.75, 1e-12);
}

TEST(Spacing, StopsD0BehindAStoppedTarget) {
  // The target drives to x = 3 and stops there for 5 s. s_T(t - 1) = 3 = s_T(t), so the
  // distance term 3 - 0.5 = 2.5 is the smaller: the reference rests at x = 2.5.
  PathHistory h = straight_history(3.0);
  for (int k = 31; k <= 80; ++k) h.push({k * 0.1, {3.0, 0.0, 0.0}, {0.0, 0.0}});
  const auto ref = h.reference({1.0, 0.5});
  ASSERT_TRUE(ref);
  EXPECT_FALSE(ref->time_branch);
  EXPECT_NEAR(ref->pose.x, 2.5, 1e-12);
  EXPECT_NEAR(ref->velocity.u, 0.0, 0.0);
  EXPECT_NEAR(ref->path_gap, 0.5, 0.0);
  // The resting run is kept as two samples, not fifty.
  EXPECT_LT(h.size(), 40u);
}

TEST(Spacing, ExtendsThePathStraightBackBeforeTheStart) {
  // One sample: target at rest at (1, 2) facing +y. d0 = 0.5: the reference is 0.5 m
  // behind along -y, at (1, 1.5), heading pi/2.
  PathHistory h(4);
  h.push({0.0, {1.0, 2.0, kPi / 2.0}, {0.0, 0.0}});
  const auto ref = h.reference({1.0, 0.5});
  ASSERT_TRUE(ref);
  EXPECT_NEAR(ref->pose.x, 1.0, 1e-12);
  EXPECT_NEAR(ref->pose.y, 1.5, 1e-12);
  EXPECT_NEAR(ref->pose.psi, kPi / 2.0, 1e-12);
}

TEST(Spacing, BeforeTheGapHasPassedTheTimeTermIsTheStart) {
  // At t = 0.4 of the straight run (x = 0.4), gap 1 s points before the first sample, when
  // the target rested at x = 0 (s = 0); the distance term is 0.4 - 0.1 = 0.3 > 0, so the
  // reference is the start pose, at rest.
  const PathHistory h = straight_history(0.4);
  const auto ref = h.reference({1.0, 0.1});
  ASSERT_TRUE(ref);
  EXPECT_TRUE(ref->time_branch);
  EXPECT_NEAR(ref->pose.x, 0.0, 1e-12);
  EXPECT_NEAR(ref->velocity.u, 0.0, 0.0);
}

TEST(Spacing, DistanceGapUsesThePathCurvature) {
  // Target on a circle of radius 2 (u = 1, r = 0.5) sampled every 0.01 s. The pure
  // distance gap of 1 m puts the reference 1 m of arc back: heading 0.5 rad behind, and
  // r_b = u_b * kappa = 1 * (1/2) = 0.5 (kappa: heading change per metre travelled).
  PathHistory h(4096);
  const double dt = 0.01;
  for (int k = 0; k <= 400; ++k) {
    const double t = k * dt;
    const double a = 0.5 * t;
    h.push({t, {2.0 * std::sin(a), 2.0 * (1.0 - std::cos(a)), wrap_angle(a)}, {1.0, 0.5}});
  }
  const auto ref = h.reference(Spacing::distance(1.0));
  ASSERT_TRUE(ref);
  EXPECT_FALSE(ref->time_branch);
  // t = 4: heading 2 rad; 1 m back along the arc (chords sum slightly shorter) ~ 1.5 rad.
  EXPECT_NEAR(ref->pose.psi, 1.5, 1e-4);
  EXPECT_NEAR(ref->velocity.u, 1.0, 1e-12);
  EXPECT_NEAR(ref->velocity.r, 0.5, 1e-4);
}

TEST(Spacing, HeadingInterpolationCrossesTheSeam) {
  // Samples at psi = pi - 0.1 and -pi + 0.1 (0.2 rad apart the short way). Halfway is pi,
  // not 0.
  PathHistory h(4);
  h.push({0.0, {0.0, 0.0, kPi - 0.1}, {1.0, 0.0}});
  h.push({1.0, {-1.0, 0.0, -kPi + 0.1}, {1.0, 0.0}});
  const auto ref = h.reference({0.5, 0.0});
  ASSERT_TRUE(ref);
  EXPECT_NEAR(std::abs(ref->pose.psi), kPi, 1e-12);
}

TEST(Spacing, IgnoresOldAndNonFiniteSamplesAndCountsOverflow) {
  PathHistory h(3);
  EXPECT_TRUE(h.push({1.0, {}, {}}));
  EXPECT_FALSE(h.push({1.0, {}, {}}));  // not newer
  EXPECT_FALSE(h.push({2.0, {NAN, 0.0, 0.0}, {}}));
  EXPECT_TRUE(h.push({2.0, {1.0, 0.0, 0.0}, {1.0, 0.0}}));
  EXPECT_TRUE(h.push({3.0, {2.0, 0.0, 0.0}, {1.0, 0.0}}));
  EXPECT_FALSE(h.overflowed());
  EXPECT_TRUE(h.push({4.0, {3.0, 0.0, 0.0}, {1.0, 0.0}}));
  EXPECT_TRUE(h.overflowed());
  EXPECT_EQ(h.size(), 3u);
  EXPECT_NEAR(h.travelled(), 3.0, 1e-12);
}

TEST(Spacing, PruneKeepsWhatLaterReferencesNeed) {
  // 30 s at 1 m/s with gap 1 s, d0 0.5: pruning after each push keeps about gap / 0.1 s
  // samples, and the reference is unchanged by it.
  PathHistory pruned(64);
  PathHistory full(1024);
  const Spacing sp{1.0, 0.5};
  for (int k = 0; k <= 300; ++k) {
    const TargetSample s{k * 0.1, {k * 0.1, 0.0, 0.0}, {1.0, 0.0}};
    pruned.push(s);
    pruned.prune(sp);
    full.push(s);
  }
  EXPECT_FALSE(pruned.overflowed());
  EXPECT_LE(pruned.size(), 13u);
  EXPECT_NEAR(pruned.reference(sp)->pose.x, full.reference(sp)->pose.x, 1e-12);
}

TEST(Spacing, PositionNoiseDoesNotMoveAStoppedTarget) {
  // The target drives 3 m and stops; its published position then jitters by +-1 cm while
  // its wheels do nothing. Distance travelled stays 3 m, so the d0 term still puts the
  // reference 0.5 m behind it (at x = 2.5), not on top of it.
  PathHistory h = straight_history(3.0);
  for (int k = 31; k <= 500; ++k) {
    const double jitter = (k % 2 == 0 ? 0.01 : -0.01);
    h.push({k * 0.1, {3.0 + jitter, -jitter, 0.0}, {0.0, 0.0}});
  }
  EXPECT_NEAR(h.travelled(), 3.0, 1e-12);
  const auto ref = h.reference({1.0, 0.5});
  ASSERT_TRUE(ref);
  EXPECT_NEAR(ref->pose.x, 2.5, 1e-9);
  EXPECT_LT(h.size(), 40u);  // the resting run is two samples
}

TEST(Spacing, ValidateNamesTheField) {
  const auto negative_gap = [] { Spacing{-1.0, 0.5}.validate(); };
  const auto nan_d0 = [] { Spacing{1.0, NAN}.validate(); };
  EXPECT_THAT(negative_gap,
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("gap_s must be >= 0 (got -1)")));
  EXPECT_THAT(nan_d0,
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("d0")));
  EXPECT_NO_THROW(Spacing::distance(2.0).validate());
}

}  // namespace
}  // namespace twr::core
