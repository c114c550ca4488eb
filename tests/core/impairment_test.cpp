#include "core/impairment.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "core/delayed_follower.hpp"

namespace twr::core {
namespace {

using ::testing::HasSubstr;

std::string error_of(const Impairment& i) {
  try {
    i.validate();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(Impairment, BadSettingsNameTheFieldAndValue) {
  EXPECT_THAT(error_of({-0.1, 0.0, 0.0, 1}),
              HasSubstr("delay must be finite and >= 0 s (got -0.1)"));
  EXPECT_THAT(error_of({0.0, NAN, 0.0, 1}),
              HasSubstr("jitter must be finite and >= 0 s (got nan)"));
  EXPECT_THAT(error_of({0.0, 0.0, 1.0, 1}), HasSubstr("loss must be in [0, 1) (got 1)"));
  EXPECT_EQ(error_of({0.1, 0.01, 0.5, 1}), "");
  EXPECT_FALSE(Impairment{}.active());
}

TEST(Impairment, SplitMix64IsTheReferenceSequence) {
  // The published first outputs of SplitMix64 from seed 0.
  SplitMix64 g(0);
  EXPECT_EQ(g.next(), 0xE220A8397B1DCDAFULL);
  EXPECT_EQ(g.next(), 0x6E789E6AA1B965F4ULL);
}

TEST(Impairment, NormalDeviatesFromSeedOneAreFixed) {
  // Marsaglia's polar method on SplitMix64(1), computed independently (Python, the same
  // steps): the same numbers with every standard library. Within 1e-15 for a libm whose
  // log may differ in the last bit.
  NormalDeviates n(1);
  const double expected[] = {0.42945220538400686,  1.5857725335739927,  0.4564552075888475,
                             -0.05392224341748633, -0.3268385200683801, 1.541644438276406};
  for (const double e : expected) EXPECT_NEAR(n.next(), e, 1e-15);
}

TEST(Impairment, NormalDeviatesHaveMeanZeroAndUnitVariance) {
  NormalDeviates n(42);
  constexpr int kN = 200000;
  double sum = 0.0, sq = 0.0;
  int beyond_two = 0;
  for (int i = 0; i < kN; ++i) {
    const double x = n.next();
    sum += x;
    sq += x * x;
    beyond_two += std::abs(x) > 2.0;
  }
  const double mean = sum / kN, var = sq / kN - mean * mean;
  EXPECT_NEAR(mean, 0.0, 0.01);  // standard error 1/sqrt(kN) = 0.0022
  EXPECT_NEAR(var, 1.0, 0.015);
  EXPECT_NEAR(static_cast<double>(beyond_two) / kN, 0.0455, 0.003);  // P(|x| > 2)
}

TEST(Impairment, DelayHoldsASampleUntilItIsDue) {
  DelayLine<int> line({0.05, 0.0, 0.0, 1}, 0);
  ASSERT_TRUE(line.offer(7, 1.0));
  std::vector<int> got;
  line.release(1.049, [&](int v) { got.push_back(v); });
  EXPECT_TRUE(got.empty());
  line.release(1.05, [&](int v) { got.push_back(v); });
  EXPECT_EQ(got, std::vector<int>{7});
  EXPECT_EQ(line.pending(), 0u);
}

TEST(Impairment, LossDropsTheStatedFractionRepeatably) {
  const auto drops = [](std::uint64_t seed) {
    DelayLine<int> line({0.0, 0.0, 0.3, seed}, 0);
    std::vector<bool> d;
    for (int i = 0; i < 20'000; ++i) d.push_back(!line.offer(i, i * 0.01));
    return d;
  };
  const auto a = drops(5);
  double fraction = 0.0;
  for (const bool d : a) fraction += d ? 1.0 : 0.0;
  fraction /= static_cast<double>(a.size());
  EXPECT_NEAR(fraction, 0.3, 0.015);  // 20k Bernoulli(0.3) draws: sigma = 0.0032
  EXPECT_EQ(a, drops(5));
  EXPECT_NE(a, drops(6));
}

TEST(Impairment, JitterStaysInItsIntervalAndCanReorder) {
  DelayLine<int> line({0.1, 0.05, 0.0, 3}, 0);
  for (int i = 0; i < 1000; ++i) line.offer(i, i * 0.001);
  std::vector<int> order;
  for (int k = 0; k <= 2000; ++k) {
    const double now = k * 0.001;
    line.release(now, [&](int v) {
      const double due_min = v * 0.001 + 0.1, due_max = v * 0.001 + 0.15;
      EXPECT_GE(now + 1e-12, due_min);
      EXPECT_LT(now - 0.001, due_max);  // released within one polling step of its due time
      order.push_back(v);
    });
  }
  ASSERT_EQ(order.size(), 1000u);
  bool reordered = false;
  for (std::size_t i = 1; i < order.size(); ++i) reordered = reordered || order[i] < order[i - 1];
  EXPECT_TRUE(reordered);
}

TEST(Impairment, AHugeDelayKeepsAtMostTheBoundAndCountsTheRest) {
  // --delay 1e6 s at 200 Hz would hold every sample for 11 days: the line keeps at most
  // kMaxPending and refuses (drops, counted) what comes beyond.
  DelayLine<int> line({1e6, 0.0, 0.0, 1}, 0);
  const std::size_t n = DelayLine<int>::kMaxPending + 1000;
  std::size_t refused = 0;
  for (std::size_t i = 0; i < n; ++i) refused += !line.offer(static_cast<int>(i), 0.005 * static_cast<double>(i));
  EXPECT_EQ(line.pending(), DelayLine<int>::kMaxPending);
  EXPECT_EQ(refused, 1000u);
  EXPECT_EQ(line.dropped(), 1000u);
}

TEST(Impairment, PredictFollowsTheArc) {
  const Posture p = predict({0.0, 0.0, 0.0}, {1.0, 1.0}, kPi / 2.0);  // quarter circle, radius 1
  EXPECT_NEAR(p.x, 1.0, 1e-12);
  EXPECT_NEAR(p.y, 1.0, 1e-12);
  EXPECT_NEAR(p.psi, kPi / 2.0, 1e-12);
  const Posture q = predict({1.0, 2.0, 0.3}, {1.0, 1.0}, -1.0);
  EXPECT_EQ(q.x, 1.0);
  EXPECT_EQ(q.psi, 0.3);
}

Tracker las_2c() { return Tracker(paper_controller("2c"), {}); }

// A target on a constant turn (u = 1, r = 0.2) from the origin, state at time t.
TargetSample turning_target(double t) {
  return {t, predict({0.0, 0.0, 0.0}, {1.0, 0.2}, t), {t > 0.0 ? 1.0 : 0.0, t > 0.0 ? 0.2 : 0.0}};
}

TEST(DelayedFollower, WithoutImpairmentIsTheFollowerItself) {
  // (The safety filter off: it would refuse this follower's reversing at the start.)
  Follower plain(las_2c(), {0.5, 0.3});
  SafetyConfig off;
  off.enabled = false;
  DelayedFollower linked(Follower(las_2c(), {0.5, 0.3}), {}, false, off);
  Posture own{-0.8, 0.1, 0.2};
  for (int k = 0; k <= 300; ++k) {
    const double t = k * 0.01;
    const TargetSample target = turning_target(t);
    plain.observe_target(target);
    linked.receive_own({t, own, {}}, t, t);
    linked.receive_target(target, t, t);
    const auto a = plain.step(own);
    const auto b = linked.step(t);
    ASSERT_TRUE(a && b);
    EXPECT_EQ(a->command.u, b->command.u);
    EXPECT_EQ(a->command.r, b->command.r);
    own = integrate_exact(own, a->command, 0.01);
  }
  EXPECT_EQ(linked.stats().held_steps, 0u);
}

TEST(DelayedFollower, CompensationSeesTheTruePresentInClosedLoop) {
  // A follower 0.2 s behind on every input, compensating, in closed loop with eq. (1) as
  // the plant, behind a target on a constant turn (it has been on it since t = -5). Its
  // prediction replays its own commands, so the error it acts on is its true error now;
  // and the target's path extended at constant velocity is the true path, so its
  // reference is the one an undelayed follower would use.
  const Spacing spacing{1.0, 0.3, SpacingPolicy::kPathDelay};
  const double dt = 0.01;
  PathHistory truth(4096);
  DelayedFollower delayed(Follower(las_2c(), spacing), {0.2, 0.0, 0.0, 1}, true);
  Posture b{-1.5, 0.3, 0.1};
  int checked = 0;
  for (int k = -500; k <= 600; ++k) {
    const double t = k * dt;
    const TargetSample target{t, predict({0.0, 0.0, 0.0}, {1.0, 0.2}, t), {1.0, 0.2}};
    truth.push(target);
    delayed.receive_own({t, b, {}}, t, t);
    delayed.receive_target(target, t, t);
    const auto cb = delayed.step(t);
    if (cb && k > -480) {
      const PostureError e = body_frame_error(b, cb->reference.pose);
      EXPECT_NEAR(cb->error.x_e, e.x_e, 1e-9) << "t = " << t;
      EXPECT_NEAR(cb->error.y_e, e.y_e, 1e-9) << "t = " << t;
      const Reference want = *truth.reference(spacing);
      EXPECT_NEAR(cb->reference.pose.x, want.pose.x, 1e-9) << "t = " << t;
      EXPECT_NEAR(cb->reference.pose.y, want.pose.y, 1e-9) << "t = " << t;
      ++checked;
    }
    b = integrate_exact(b, cb ? cb->command : Velocity{}, dt);
  }
  EXPECT_GT(checked, 1000);
  EXPECT_NEAR(delayed.stats().own_age, 0.2, 1e-9);
}

// A target at rest at the origin until t = 1, then on a constant turn (u = 1, r = 0.2).
TargetSample starting_target(double t) {
  if (t <= 1.0) return {t, {0.0, 0.0, 0.0}, {}};
  return {t, predict({0.0, 0.0, 0.0}, {1.0, 0.2}, t - 1.0), {1.0, 0.2}};
}

TEST(DelayedFollower, WithoutCompensationADelayMovesThePath) {
  const Spacing spacing{0.5, 0.5};
  Follower undelayed(las_2c(), spacing);
  DelayedFollower delayed(Follower(las_2c(), spacing), {0.2, 0.0, 0.0, 1}, false);
  Posture a{-0.5, 0.0, 0.0}, b = a;
  for (int k = 0; k <= 600; ++k) {
    const double t = k * 0.01;
    undelayed.observe_target(starting_target(t));
    delayed.receive_own({t, b, {}}, t, t);
    delayed.receive_target(starting_target(t), t, t);
    const auto ca = undelayed.step(a);
    const auto cb = delayed.step(t);
    a = integrate_exact(a, ca->command, 0.01);
    b = integrate_exact(b, cb ? cb->command : Velocity{}, 0.01);
  }
  EXPECT_GT(std::hypot(a.x - b.x, a.y - b.y), 0.05);
}

TEST(DelayedFollower, ALostOwnStateHoldsTheStep) {
  DelayedFollower f(Follower(las_2c(), {0.5, 0.3}), {0.0, 0.0, 0.5, 9}, false);
  std::uint64_t lost = 0;
  for (int k = 0; k <= 1000; ++k) {
    const double t = k * 0.01;
    f.receive_own(turning_target(t - 0.7), t, t);
    f.receive_target(turning_target(t), t, t);
    f.step(t);
    lost = f.stats().own_dropped;
  }
  EXPECT_GT(lost, 400u);
  EXPECT_LT(lost, 600u);
  // A step is held exactly when its own state was lost (after the first delivered one).
  EXPECT_LE(f.stats().held_steps, lost);
  EXPECT_GE(f.stats().held_steps + 10, lost);
}

}  // namespace
}  // namespace twr::core
